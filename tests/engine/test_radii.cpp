// Seeded polydisperse radii (docs/physics.md, Grains): N(0.5, 0.1) with draws outside
// [0.2241, 0.7402] redrawn, i.e. a TRUNCATED normal. Its mean and sd are computed
// here from the closed form and compared with large samples within their
// statistical error; the truncation shifts the mean by -0.0013 and the sd by
// -0.0040, which 10^6 draws resolve (standard errors 1e-4 and 7e-5), so a sampler
// that clipped instead of redrawing, or ignored the range, or drew from another
// distribution, fails. Reproducibility: the same seed gives the same radii bit for
// bit, another seed other radii.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "radii.hpp"

namespace {

using granular::RadiusDistribution;

constexpr double kPi = 3.14159265358979323846;

double phi(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi); }
double Phi(double z) { return 0.5 * (1.0 + std::erf(z / std::sqrt(2.0))); }

struct Truncated {
  double mean, sd;
};

// Normal(mu, sigma) truncated to [a, b]: with alpha = (a - mu)/sigma, beta = (b -
// mu)/sigma, Z = Phi(beta) - Phi(alpha),
//   mean = mu + sigma (phi(alpha) - phi(beta)) / Z,
//   var  = sigma^2 [1 + (alpha phi(alpha) - beta phi(beta)) / Z - ((phi(alpha) - phi(beta)) / Z)^2].
Truncated truncated_normal(const RadiusDistribution& d) {
  const double al = (d.min - d.mean) / d.sd, be = (d.max - d.mean) / d.sd;
  const double Z = Phi(be) - Phi(al);
  const double shift = (phi(al) - phi(be)) / Z;
  const double var = d.sd * d.sd * (1.0 + (al * phi(al) - be * phi(be)) / Z - shift * shift);
  return {d.mean + d.sd * shift, std::sqrt(var)};
}

double truncated_cdf(const RadiusDistribution& d, double r) {
  const double al = (d.min - d.mean) / d.sd, be = (d.max - d.mean) / d.sd;
  const double z = std::clamp((r - d.mean) / d.sd, al, be);
  return (Phi(z) - Phi(al)) / (Phi(be) - Phi(al));
}

struct Moments {
  double mean, sd, min, max;
};

Moments moments(const std::vector<double>& r) {
  double sum = 0.0;
  for (double v : r) sum += v;
  const double mean = sum / r.size();
  double ss = 0.0;
  for (double v : r) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / (r.size() - 1)), *std::min_element(r.begin(), r.end()),
          *std::max_element(r.begin(), r.end())};
}

// The seed's distribution, 10^5 and 10^6 draws: every radius in [min, max]; mean
// and sd within 4 standard errors of the truncated normal's (sd / sqrt(n) for the
// mean, sd / sqrt(2n) for the sd: exact for a normal sample, conservative for the
// truncated one, whose kurtosis is below 3).
TEST(Radii, TruncatedNormalMoments) {
  RadiusDistribution d;  // mean 0.5, sd 0.1, [0.2241, 0.7402], seed 1
  const Truncated t = truncated_normal(d);
  {
    // The closed form itself, against Simpson's rule on the truncated density.
    const int K = 20000;
    const double h = (d.max - d.min) / K;
    double z = 0.0, m1 = 0.0, m2 = 0.0;
    for (int k = 0; k <= K; ++k) {
      const double r = d.min + k * h;
      const double w = (k == 0 || k == K) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      const double p = w * phi((r - d.mean) / d.sd);
      z += p, m1 += p * r, m2 += p * r * r;
    }
    const double mean = m1 / z;
    EXPECT_NEAR(t.mean, mean, 1e-10);
    EXPECT_NEAR(t.sd, std::sqrt(m2 / z - mean * mean), 1e-9);
  }
  for (int n : {100000, 1000000}) {
    SCOPED_TRACE(n);
    const std::vector<double> r = granular::draw_radii(d, n);
    ASSERT_EQ(static_cast<int>(r.size()), n);
    const Moments m = moments(r);
    EXPECT_GE(m.min, d.min);
    EXPECT_LE(m.max, d.max);
    const double se_mean = t.sd / std::sqrt(double(n)), se_sd = t.sd / std::sqrt(2.0 * n);
    std::printf("[radii] n = %d: mean %.6f (truncated %.6f, untruncated %.1f; se %.1e), sd %.6f (truncated %.6f, "
                "untruncated %.1f; se %.1e), range [%.4f, %.4f]\n",
                n, m.mean, t.mean, d.mean, se_mean, m.sd, t.sd, d.sd, se_sd, m.min, m.max);
    EXPECT_NEAR(m.mean, t.mean, 4.0 * se_mean);
    EXPECT_NEAR(m.sd, t.sd, 4.0 * se_sd);
    if (n == 1000000) {
      // Resolves the truncation: the untruncated moments are many errors away.
      EXPECT_GT(std::abs(m.mean - d.mean), 8.0 * se_mean);
      EXPECT_GT(std::abs(m.sd - d.sd), 8.0 * se_sd);
      // The draws fill the range: nothing piles up at the ends as clipping would.
      const double eps = 1e-3;
      const long long at_ends =
          std::count_if(r.begin(), r.end(), [&](double v) { return v < d.min + eps || v > d.max - eps; });
      const double expected = n * (truncated_cdf(d, d.min + eps) + 1.0 - truncated_cdf(d, d.max - eps));
      EXPECT_LT(at_ends, expected + 5.0 * std::sqrt(expected));
    }
  }
}

// The shape, not only two moments: Kolmogorov-Smirnov distance to the truncated
// normal's CDF on 10^5 draws below 1.63 / sqrt(n), the 1% critical value.
TEST(Radii, KolmogorovSmirnovAgainstTruncatedNormal) {
  for (std::uint64_t seed : {1u, 2u, 12345u}) {
    RadiusDistribution d;
    d.seed = seed;
    std::vector<double> r = granular::draw_radii(d, 100000);
    std::sort(r.begin(), r.end());
    double D = 0.0;
    const double n = static_cast<double>(r.size());
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double F = truncated_cdf(d, r[k]);
      D = std::max({D, std::abs(F - k / n), std::abs(F - (k + 1) / n)});
    }
    std::printf("[radii] seed %llu: KS distance %.2e (1%% critical %.2e)\n",
                static_cast<unsigned long long>(seed), D, 1.63 / std::sqrt(n));
    EXPECT_LT(D, 1.63 / std::sqrt(n)) << "seed " << seed;
  }
}

// A narrower, off-centre truncation where the moments move a lot: the same
// closed form must hold (mean 0.5, sd 0.1, range [0.45, 0.7]).
TEST(Radii, StronglyTruncatedMoments) {
  RadiusDistribution d;
  d.min = 0.45;
  d.max = 0.7;
  d.seed = 9;
  const Truncated t = truncated_normal(d);
  const int n = 200000;
  const Moments m = moments(granular::draw_radii(d, n));
  EXPECT_GE(m.min, d.min);
  EXPECT_LE(m.max, d.max);
  EXPECT_NEAR(m.mean, t.mean, 4.0 * t.sd / std::sqrt(double(n)));
  EXPECT_NEAR(m.sd, t.sd, 4.0 * t.sd / std::sqrt(2.0 * n));
  EXPECT_GT(t.mean - 0.5, 0.03);  // the truncation matters here
}

TEST(Radii, SameSeedSameRadiiOtherSeedOtherRadii) {
  RadiusDistribution d;
  d.seed = 42;
  const std::vector<double> a = granular::draw_radii(d, 10000);
  const std::vector<double> b = granular::draw_radii(d, 10000);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double))) << "not bit-identical";
  // A longer draw starts with the shorter one (one stream, no reseeding).
  const std::vector<double> c = granular::draw_radii(d, 20000);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), c.begin()));
  d.seed = 43;
  const std::vector<double> other = granular::draw_radii(d, 10000);
  int same = 0;
  for (std::size_t k = 0; k < a.size(); ++k) same += a[k] == other[k];
  EXPECT_LT(same, 5);
  // The default seed's first radii are pinned (std::mt19937_64 and the polar method
  // are fully specified, so these bits hold on every machine and library). The
  // values were printed (%.17g, which round-trips) by this test's first run.
  RadiusDistribution seed_default;
  const std::vector<double> first = granular::draw_radii(seed_default, 3);
  EXPECT_EQ(first[0], 0.49606000432458447);
  EXPECT_EQ(first[1], 0.46131682383789607);
  EXPECT_EQ(first[2], 0.47510521536648548);
}

}  // namespace
