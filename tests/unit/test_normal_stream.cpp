// The ziggurat normal stream (core/normal_stream): its distribution, against the normal CDF at
// many points (the layers, the wedges and the tail each carry part of the mass), and its
// moments and independence of successive values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/normal_stream.h"

namespace binsynth {

TEST(NormalStream, MatchesTheNormalDistribution) {
  Rng rng(deriveSeed(7, 0, "normal-test"));
  NormalStream n(rng);
  const int N = 4000000;
  std::vector<double> edges;
  for (double e = -4.5; e <= 4.5 + 1e-9; e += 0.25) edges.push_back(e);
  std::vector<int64_t> below(edges.size(), 0);
  double sum = 0, sum2 = 0, sum4 = 0, lag = 0, prev = 0;
  int64_t beyondTail = 0;
  for (int i = 0; i < N; ++i) {
    const double x = n.next();
    sum += x, sum2 += x * x, sum4 += x * x * x * x, lag += x * prev, prev = x;
    beyondTail += std::abs(x) > 3.442619855899;
    for (size_t e = 0; e < edges.size(); ++e) below[e] += x < edges[e];
  }
  EXPECT_NEAR(sum / N, 0.0, 0.002);
  EXPECT_NEAR(sum2 / N, 1.0, 0.003);
  EXPECT_NEAR(sum4 / N, 3.0, 0.03);   // kurtosis: the tails have the right weight
  EXPECT_NEAR(lag / N, 0.0, 0.002);   // successive values uncorrelated
  // P(|x| > r) = 2 (1 - Phi(r)) = 5.76e-4 at the ziggurat's tail start.
  EXPECT_NEAR(double(beyondTail) / N, std::erfc(3.442619855899 / std::sqrt(2.0)), 6e-5);
  double worst = 0;  // in standard errors of the binomial count
  for (size_t e = 0; e < edges.size(); ++e) {
    const double p = 0.5 * std::erfc(-edges[e] / std::sqrt(2.0));
    const double se = std::sqrt(std::max(p * (1 - p), 1e-12) / N);
    worst = std::max(worst, std::abs(double(below[e]) / N - p) / std::max(se, 1e-7));
  }
  EXPECT_LT(worst, 5.0);
}

}  // namespace binsynth
