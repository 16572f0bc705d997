#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/fast_exp.h"

namespace binsynth {

namespace {
// Distance in units in the last place between two positive floats.
int64_t ulps(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  return std::llabs(int64_t(ia) - int64_t(ib));
}
}  // namespace

// Against the C library's double exp, rounded to float, on 2 million points of [-87, 0] and
// at the ends of the reduction intervals (x = (k + 1/2) ln2).
TEST(FastExp, WithinTwoUlpOfExpOverTheNonPositiveRange) {
  EXPECT_EQ(expNonPositive(0.0f), 1.0f);
  EXPECT_EQ(expNonPositive(-0.0f), 1.0f);
  int64_t worst = 0;
  auto check = [&](float x) {
    const float want = static_cast<float>(std::exp(double(x)));
    const int64_t d = ulps(expNonPositive(x), want);
    worst = std::max(worst, d);
    ASSERT_LE(d, 2) << "x = " << x << ": " << expNonPositive(x) << " vs " << want;
  };
  for (int k = 0; k <= 2000000; ++k) check(-87.0f * float(k) / 2000000.0f);
  for (int k = 0; k < 125; ++k)
    for (float dx : {-1e-6f, 0.0f, 1e-6f}) check(std::min(0.0f, -float((k + 0.5) * 0.6931471805599453) + dx));
  EXPECT_LE(worst, 2);
  // Below the float range's normal numbers: 0, never garbage.
  EXPECT_EQ(expNonPositive(-88.0f), 0.0f);
  EXPECT_EQ(expNonPositive(-1e30f), 0.0f);
  EXPECT_EQ(expNonPositive(-INFINITY), 0.0f);
}

}  // namespace binsynth
