// The lemma regression of lemma_checks_test.cc at 10,000 sampled states per (problem, method)
// (ctest label "slow").
#define FBV_LEMMA_SAMPLES 10000
#include "tests/verify/lemma_checks_test.cc"
