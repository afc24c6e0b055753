// Tests of psd::ContinuousDistribution: stratified samples of N = 10^5 against the analytic
// moments of the truncated distributions (computed here independently, by closed forms and by
// quadrature), the inverse CDF in both tails, reproducibility and input validation.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pebblepack/core/random.h"
#include "pebblepack/psd/continuous_distribution.h"

namespace pebblepack::psd {
namespace {

using ::testing::HasSubstr;

constexpr double PI = 3.14159265358979323846;
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr std::size_t N = 100000;

double pdf_normal(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * PI); }
double cdf_normal(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// Composite Simpson rule of `f` over [a, b] with 2 * `half` intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int half = 20000) {
  const double h = (b - a) / (2 * half);
  double sum = f(a) + f(b);
  for (int i = 1; i < 2 * half; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
  return sum * h / 3;
}

struct Moments {
  double mean = 0.0;
  double variance = 0.0;
  double mean_cube = 0.0;
};

Moments sample_moments(const std::vector<double>& d) {
  Moments m;
  for (double x : d) {
    m.mean += x;
    m.mean_cube += x * x * x;
  }
  m.mean /= static_cast<double>(d.size());
  m.mean_cube /= static_cast<double>(d.size());
  for (double x : d) m.variance += (x - m.mean) * (x - m.mean);
  m.variance /= static_cast<double>(d.size() - 1);
  return m;
}

/// The sample's mean and variance against `mean` and `variance` within `k` standard errors of
/// independent sampling (stratified sampling is far tighter, so this must hold easily), and its
/// mean cube against `mean_cube` to a relative 1e-3.
void expect_moments(const std::vector<double>& d, double mean, double variance, double mean_cube,
                    double k = 3.0) {
  const Moments m = sample_moments(d);
  const double n = static_cast<double>(d.size());
  EXPECT_NEAR(m.mean, mean, k * std::sqrt(variance / n));
  // Standard error of the sample variance, bounded by that of a distribution with kurtosis 9.
  EXPECT_NEAR(m.variance, variance, k * variance * std::sqrt(8.0 / n));
  EXPECT_NEAR(m.mean_cube, mean_cube, 1e-3 * mean_cube);
}

/// Every number CDF point of the stratified sample is within 1/N (+ rounding) of the CDF.
void expect_stratified(const ContinuousDistribution& x, std::vector<double> d) {
  std::sort(d.begin(), d.end());
  const double n = static_cast<double>(d.size());
  for (std::size_t i = 0; i < d.size(); i += 997) {
    EXPECT_NEAR(x.cdf(d[i]), (static_cast<double>(i) + 0.5) / n, 0.5 / n + 1e-12) << i;
  }
}

TEST(ContinuousDistribution, UniformSampleHasTheUniformMoments) {
  auto engine = core::make_random_engine(7);
  const auto x = ContinuousDistribution::uniform(1.0, 3.0);
  const auto d = x.sample(N, engine);
  ASSERT_EQ(d.size(), N);
  for (double v : d) {
    ASSERT_GE(v, 1.0);
    ASSERT_LE(v, 3.0);
  }
  // Mean 2, variance 2^2 / 12, E[d^3] = (3^4 - 1^4) / (4 * 2) = 10.
  expect_moments(d, 2.0, 1.0 / 3.0, 10.0);
  EXPECT_NEAR(x.mean_diameter(), 2.0, 1e-15);
  EXPECT_NEAR(x.std_diameter(), std::sqrt(1.0 / 3.0), 1e-14);
  EXPECT_NEAR(x.mean_volume(), PI / 6 * 10.0, 1e-13);
  expect_stratified(x, d);
  // Stratification: the sample mean is far closer than independent draws would be.
  EXPECT_NEAR(sample_moments(d).mean, 2.0, 1e-5);
}

TEST(ContinuousDistribution, TruncatedNormalSampleHasTheTruncatedMoments) {
  // mu = 1, sigma = 0.3 on [0.5, 2]: the textbook moments of the truncated normal.
  const double mu = 1.0, sigma = 0.3, a = 0.5, b = 2.0;
  const double al = (a - mu) / sigma, be = (b - mu) / sigma;
  const double z = cdf_normal(be) - cdf_normal(al);
  const double shift = (pdf_normal(al) - pdf_normal(be)) / z;
  const double mean = mu + sigma * shift;
  const double variance =
      sigma * sigma * (1 + (al * pdf_normal(al) - be * pdf_normal(be)) / z - shift * shift);
  const auto density = [&](double d) { return pdf_normal((d - mu) / sigma) / (sigma * z); };
  const double mean_cube = simpson([&](double d) { return d * d * d * density(d); }, a, b);

  const auto x = ContinuousDistribution::normal(mu, sigma, a, b);
  EXPECT_NEAR(x.mean_diameter(), mean, 1e-14);
  EXPECT_NEAR(x.std_diameter(), std::sqrt(variance), 1e-13);
  EXPECT_NEAR(x.moment(3), mean_cube, 1e-10);
  auto engine = core::make_random_engine(3);
  const auto d = x.sample(N, engine);
  EXPECT_GE(*std::min_element(d.begin(), d.end()), a);
  EXPECT_LE(*std::max_element(d.begin(), d.end()), b);
  expect_moments(d, mean, variance, mean_cube);
  expect_stratified(x, d);
}

TEST(ContinuousDistribution, NormalIsTruncatedAtZeroByDefault) {
  // mu = 1, sigma = 0.5: 2.3 % of the parent lies below 0 and is cut off.
  const auto x = ContinuousDistribution::normal(1.0, 0.5);
  EXPECT_EQ(x.min_diameter(), 0.0);
  EXPECT_EQ(x.max_diameter(), INF);
  const double al = -2.0;
  const double z = 1 - cdf_normal(al);
  const double shift = pdf_normal(al) / z;
  const double mean = 1.0 + 0.5 * shift;
  const double variance = 0.25 * (1 + al * pdf_normal(al) / z - shift * shift);
  const double mean_cube = simpson(
      [&](double d) { return d * d * d * pdf_normal((d - 1.0) / 0.5) / (0.5 * z); }, 0.0, 12.0);
  EXPECT_NEAR(x.mean_diameter(), mean, 1e-14);
  EXPECT_NEAR(x.moment(3), mean_cube, 1e-10);
  auto engine = core::make_random_engine(11);
  const auto d = x.sample(N, engine);
  for (double v : d) ASSERT_GT(v, 0.0);
  expect_moments(d, mean, variance, mean_cube);
  expect_stratified(x, d);
}

TEST(ContinuousDistribution, LognormalHasTheGivenMeanAndStandardDeviation) {
  const double m = 1e-3, s = 0.3e-3;
  const auto x = ContinuousDistribution::lognormal(m, s);
  EXPECT_NEAR(x.mean_diameter(), m, 1e-15);
  EXPECT_NEAR(x.std_diameter(), s, 1e-15);
  // E[d^3] = exp(3 mu + 9 sigma^2 / 2) with sigma^2 = ln(1 + s^2/m^2), mu = ln m - sigma^2/2.
  const double s2 = std::log(1 + (s / m) * (s / m));
  const double mean_cube = std::exp(3 * (std::log(m) - s2 / 2) + 4.5 * s2);
  EXPECT_NEAR(x.moment(3), mean_cube, 1e-12 * mean_cube);
  auto engine = core::make_random_engine(5);
  const auto d = x.sample(N, engine);
  expect_moments(d, m, s * s, mean_cube);
  expect_stratified(x, d);
}

TEST(ContinuousDistribution, TruncatedLognormalAgainstQuadrature) {
  const double m = 1e-3, s = 0.4e-3, a = 0.6e-3, b = 1.6e-3;
  const double s2 = std::log(1 + (s / m) * (s / m));
  const double mu = std::log(m) - s2 / 2, sigma = std::sqrt(s2);
  const auto parent = [&](double d) {
    return pdf_normal((std::log(d) - mu) / sigma) / (sigma * d);
  };
  const double z = simpson(parent, a, b);
  const auto moment = [&](int k) {
    return simpson([&](double d) { return std::pow(d, k) * parent(d); }, a, b) / z;
  };
  const double mean = moment(1);
  const double variance = moment(2) - mean * mean;
  const auto x = ContinuousDistribution::lognormal(m, s, a, b);
  EXPECT_NEAR(x.mean_diameter(), mean, 1e-12 * mean);
  EXPECT_NEAR(x.std_diameter(), std::sqrt(variance), 1e-9 * std::sqrt(variance));
  EXPECT_NEAR(x.moment(3), moment(3), 1e-10 * moment(3));
  auto engine = core::make_random_engine(9);
  const auto d = x.sample(N, engine);
  expect_moments(d, mean, variance, moment(3));
  expect_stratified(x, d);
}

TEST(ContinuousDistribution, QuantileInvertsTheCdfInBothTails) {
  const std::vector<ContinuousDistribution> cases = {
      ContinuousDistribution::uniform(0.5, 1.5),
      ContinuousDistribution::normal(1.0, 0.3, 0.5, 2.0),
      ContinuousDistribution::normal(1.0, 0.5),
      ContinuousDistribution::normal(1.0, 0.01),
      ContinuousDistribution::lognormal(1.0, 0.3),
      // sigma^2 = ln 10: the lower bound lies above the median (both bounds in the upper tail of
      // ln d), where a naive Phi(alpha) + p Z would lose every digit.
      ContinuousDistribution::lognormal(1.0, 3.0, 0.9, 50.0),
      ContinuousDistribution::lognormal(1.0, 3.0, 0.9),
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto& x = cases[c];
    for (double p : {1e-15, 1e-9, 1e-4, 0.01, 0.3, 0.5, 0.7, 0.99, 1 - 1e-6, 1 - 1e-12}) {
      const double d = x.quantile(p);
      ASSERT_TRUE(std::isfinite(d)) << c << " " << p;
      EXPECT_GE(d, x.min_diameter());
      EXPECT_LE(d, x.max_diameter());
      const double tolerance = 1e-9 * std::min(p, 1 - p) + 1e-15;
      EXPECT_NEAR(x.cdf(d), p, tolerance) << "case " << c << ", p = " << p;
    }
    EXPECT_EQ(x.quantile(0.0), x.min_diameter()) << c;
    EXPECT_EQ(x.cdf(x.min_diameter()), 0.0);
  }
}

TEST(ContinuousDistribution, SameSeedSameDiametersDifferentSeedDifferent) {
  const auto x = ContinuousDistribution::normal(1.0, 0.2, 0.5, 1.5);
  auto e1 = core::make_random_engine(1, 4);
  auto e2 = core::make_random_engine(1, 4);
  auto e3 = core::make_random_engine(2, 4);
  const auto a = x.sample(1000, e1);
  EXPECT_EQ(a, x.sample(1000, e2));
  const auto c = x.sample(1000, e3);
  EXPECT_NE(a, c);
  // The order carries no size information: the sample is shuffled, not sorted.
  EXPECT_FALSE(std::is_sorted(a.begin(), a.end()));
  // ... and is a stratified sample whatever the seed: sorted, both are close.
  auto sa = a, sc = c;
  std::sort(sa.begin(), sa.end());
  std::sort(sc.begin(), sc.end());
  for (std::size_t i = 10; i < 990; ++i) EXPECT_NEAR(sa[i], sc[i], 0.02) << i;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

TEST(ContinuousDistribution, RejectsBadParametersNamingThem) {
  EXPECT_THAT(error_of([] { ContinuousDistribution::uniform(0.0, 1.0); }),
              HasSubstr("uniform distribution: min_diameter must be a finite number > 0 (got 0)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::uniform(2.0, 1.0); }),
              HasSubstr("max_diameter must be a finite number > min_diameter = 2 (got 1)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::uniform(1.0, INF); }),
              HasSubstr("max_diameter must be a finite number"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::normal(1.0, 0.0); }),
              HasSubstr("normal distribution: std_diameter must be a finite number > 0 (got 0)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::lognormal(-1.0, 0.1); }),
              HasSubstr("lognormal distribution: mean_diameter must be a finite number > 0"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::normal(1.0, 0.1, -0.5); }),
              HasSubstr("min_diameter must be a finite number >= 0 (got -0.5)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::normal(1.0, 0.1, 0.5, 0.5); }),
              HasSubstr("max_diameter must be > min_diameter = 0.5 (got 0.5)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::normal(3.0, 0.1, 0.5, 2.0); }),
              HasSubstr("mean_diameter must lie in [min_diameter, max_diameter] = [0.5, 2] (got "
                        "3)"));
  EXPECT_THAT(error_of([] { ContinuousDistribution::uniform(1.0, 2.0).quantile(1.5); }),
              HasSubstr("quantile needs p in [0, 1] (got 1.5)"));
}

}  // namespace
}  // namespace pebblepack::psd
