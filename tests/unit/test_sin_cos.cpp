#include <gtest/gtest.h>

#include <cmath>

#include "core/sin_cos.h"

namespace binsynth {

// Against the C library's sin and cos on 4 million points of [-10, 10] (the samplers use
// [-pi, 4 pi]), at the quadrant boundaries n pi/2 and around them, and at far angles.
TEST(SinCos, WithinFourTimesTenToTheMinusSixteenOfTheLibrary) {
  double worst = 0, worstX = 0;
  auto check = [&](double x) {
    const SinCos r = sinCos(x);
    const double e = std::max(std::abs(r.sin - std::sin(x)), std::abs(r.cos - std::cos(x)));
    if (e > worst) worst = e, worstX = x;
  };
  for (int k = 0; k <= 4000000; ++k) check(-10.0 + 20.0 * k / 4000000.0);
  for (int n = -40; n <= 40; ++n)
    for (double dx : {-1e-9, -1e-15, 0.0, 1e-15, 1e-9}) check(n * 1.5707963267948966 + dx);
  for (int k = 0; k <= 100000; ++k) check(-1000.0 + 2000.0 * k / 100000.0);
  EXPECT_LE(worst, 4e-16) << "at x = " << worstX;
  // Exact where the polynomials start: sin 0 = 0, cos 0 = 1, and sin^2 + cos^2 = 1 to rounding.
  EXPECT_EQ(sinCos(0.0).sin, 0.0);
  EXPECT_EQ(sinCos(0.0).cos, 1.0);
  for (double x : {0.3, 1.7, 2.9, 4.4, 6.0}) EXPECT_NEAR(sinCos(x).sin * sinCos(x).sin + sinCos(x).cos * sinCos(x).cos, 1.0, 1e-15);
}

// The quarter-range polynomial alone, over all of |t| <= pi/4.
TEST(SinCos, QuarterRangePolynomialsMatchTheLibrary) {
  double worst = 0, worstT = 0;
  for (int k = 0; k <= 1000000; ++k) {
    const double t = -0.78539816339744831 + 1.5707963267948966 * k / 1000000.0;
    const SinCos r = sinCosQuarter(t);
    const double e = std::max(std::abs(r.sin - std::sin(t)), std::abs(r.cos - std::cos(t)));
    if (e > worst) worst = e, worstT = t;
  }
  EXPECT_LE(worst, 2.5e-16) << "at t = " << worstT;
}

}  // namespace binsynth
