// The Ipopt cross-checks of controllers_test.cc on 1,000 random states (ctest label "slow").
#define FBV_CROSS_STATES 1000
#include "tests/verify/controllers_test.cc"
