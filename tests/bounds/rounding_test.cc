#include <gtest/gtest.h>

#include "bounds/interval.h"

namespace fbv::bounds {
namespace {

TEST(RoundingSelfTest, PassesInThisBuild) { EXPECT_EQ(RoundingSelfTest(), ""); }

}  // namespace
}  // namespace fbv::bounds
