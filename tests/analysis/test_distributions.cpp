// PDFs, CDFs, normalisation and the single figures of a distribution (physics.md §7).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "analysis/distributions.h"
#include "analysis/force_figures.h"
#include "core/errors.h"

using namespace forcechain;
using namespace forcechain::analysis;

namespace {

std::vector<double> exponential_sample(std::size_t n, double beta, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::exponential_distribution<double> exponential(beta);
  std::vector<double> v(n);
  for (double& x : v) x = exponential(engine);
  return v;
}

double integral(const Histogram& h) {
  double sum = 0;
  for (std::size_t k = 0; k < h.bins(); ++k) sum += h.density[k] * h.width(k);
  return sum;
}

}  // namespace

TEST(Pdf, LinearAndLogarithmicBinsIntegrateToOne) {
  // Automatic range = [min, max]: every value is inside, so Σ ρ·Δ = 1 to rounding (1e-12).
  const auto v = exponential_sample(10000, 1.0, 1);
  for (bool logarithmic : {false, true}) {
    const Histogram h = pdf(v, BinSpec{37, logarithmic, std::nullopt, std::nullopt});
    EXPECT_EQ(h.outside, 0u);
    EXPECT_EQ(h.samples, v.size());
    EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), std::size_t(0)), v.size());
    EXPECT_NEAR(h.integral, 1.0, 1e-12);
    EXPECT_NEAR(integral(h), h.integral, 1e-12);
    EXPECT_EQ(h.logarithmic, logarithmic);
    EXPECT_EQ(h.edges.size(), 38u);
  }
}

TEST(Pdf, LogarithmicEdgesAreEquallySpacedInLogAndExactAtTheEnds) {
  const Histogram h = pdf({0.5}, BinSpec{4, true, 0.01, 100.0});
  EXPECT_EQ(h.edges.front(), 0.01);
  EXPECT_EQ(h.edges.back(), 100.0);
  for (std::size_t k = 0; k <= 4; ++k) EXPECT_NEAR(std::log10(h.edges[k]), -2.0 + double(k), 1e-12);
  EXPECT_NEAR(h.centre(1), 0.1 * std::sqrt(10.0), 1e-12);  // geometric centre of [0.1, 1]
  // The one value sits in bin [0.1, 1): density 1/(1 · 0.9).
  EXPECT_EQ(h.counts[1], 1u);
  EXPECT_NEAR(h.density[1], 1 / 0.9, 1e-12);
}

TEST(Pdf, BinsAreRightOpenExceptTheLast) {
  // Edges 0, 1, 2, 3, 4 (exactly representable): a value on an inner edge belongs to the bin
  // that starts there; the upper end belongs to the last bin; values beyond are outside.
  const std::vector<double> v{0.0, 1.0, 1.0, 2.0, 2.5, 4.0, -0.1, 4.1};
  const Histogram h = pdf(v, BinSpec{4, false, 0.0, 4.0});
  ASSERT_EQ(h.bins(), 4u);
  EXPECT_EQ(h.counts[0], 1u);  // 0
  EXPECT_EQ(h.counts[1], 2u);  // 1, 1
  EXPECT_EQ(h.counts[2], 2u);  // 2, 2.5
  EXPECT_EQ(h.counts[3], 1u);  // 4 (closed last bin)
  EXPECT_EQ(h.outside, 2u);    // −0.1, 4.1
  EXPECT_EQ(h.samples, 8u);
  // Density is per all samples: Σ ρ·Δ = 6/8 with two outside.
  EXPECT_NEAR(h.integral, 6.0 / 8.0, 1e-15);
  EXPECT_NEAR(h.density[1], 2.0 / 8.0, 1e-15);
}

TEST(Pdf, EdgesOfAThirdAreDecidedAgainstTheStoredEdges) {
  // 0.1·k is not exact in binary: the stored edge decides, so a value equal to the stored
  // edge h.edges[k] always lands in bin k.
  const Histogram probe = pdf({0.0, 1.0}, BinSpec{10, false, 0.0, 1.0});
  std::vector<double> v(probe.edges.begin(), probe.edges.end());
  const Histogram h = pdf(v, BinSpec{10, false, 0.0, 1.0});
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(h.counts[k], 1u) << k;
  EXPECT_EQ(h.counts[9], 2u);  // its lower edge and the closed upper end
}

TEST(Pdf, AutomaticLogarithmicRangeSkipsNonPositiveValues) {
  const Histogram h =
      pdf({-1.0, 0.0, 0.1, 1.0, 10.0}, BinSpec{2, true, std::nullopt, std::nullopt});
  EXPECT_EQ(h.edges.front(), 0.1);
  EXPECT_EQ(h.edges.back(), 10.0);
  EXPECT_EQ(h.outside, 2u);
  EXPECT_NEAR(h.integral, 3.0 / 5.0, 1e-15);
}

TEST(Pdf, EmptyOrSingleValuedSampleIsAnInputError) {
  EXPECT_THROW(pdf({}, BinSpec{}), InputError);
  EXPECT_THROW(pdf({2.0, 2.0, 2.0}, BinSpec{}), InputError);  // no automatic range
  EXPECT_THROW(pdf({1.0, 2.0}, BinSpec{0, false, std::nullopt, std::nullopt}), InputError);
  EXPECT_THROW(pdf({1.0, 2.0}, BinSpec{5, false, 3.0, 1.0}), InputError);
  EXPECT_THROW(pdf({1.0, 2.0}, BinSpec{5, true, 0.0, 1.0}), InputError);
  EXPECT_THROW(pdf({-1.0, -2.0}, BinSpec{5, true, std::nullopt, std::nullopt}), InputError);
  EXPECT_THROW(pdf({1.0, NAN}, BinSpec{}), InputError);
  // A single value with a given range is a valid (one-count) PDF.
  const Histogram h = pdf({2.0}, BinSpec{4, false, 0.0, 4.0});
  EXPECT_NEAR(h.integral, 1.0, 1e-15);
  EXPECT_NEAR(h.density[2], 1.0, 1e-15);
}

TEST(Pdf, ExponentialDensityMatchesItsBinAverages) {
  // 10^5 values: each bin's density is within 5 Poisson σ of the exact bin average of
  // β e^{−βf} (5σ: 30 bins checked at once, so a 3σ band would fail by chance now and then).
  const double beta = 1.3;
  const auto v = exponential_sample(100000, beta, 7);
  const Histogram h = pdf(v, BinSpec{30, false, 0.0, 3.0});
  for (std::size_t k = 0; k < h.bins(); ++k) {
    const double p = std::exp(-beta * h.edges[k]) - std::exp(-beta * h.edges[k + 1]);
    const double expected = p / h.width(k);
    const double sigma = std::sqrt(p * (1 - p) / double(h.samples)) / h.width(k);
    EXPECT_NEAR(h.density[k], expected, 5 * sigma) << "bin " << k;
  }
}

TEST(Cdf, MergesTiesAndEndsAtOne) {
  const Cdf c = cdf({3.0, 1.0, 2.0, 2.0});
  ASSERT_EQ(c.values, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_DOUBLE_EQ(c.probability[0], 0.25);
  EXPECT_DOUBLE_EQ(c.probability[1], 0.75);
  EXPECT_DOUBLE_EQ(c.probability[2], 1.0);
  EXPECT_THROW(cdf({}), InputError);
  const Cdf single = cdf({5.0, 5.0});
  ASSERT_EQ(single.values.size(), 1u);
  EXPECT_DOUBLE_EQ(single.probability[0], 1.0);
}

TEST(Cdf, FollowsTheExponentialCdf) {
  // Kolmogorov–Smirnov: sup |F_n − F| < 1.63/√n fails with probability 1% (α = 0.01).
  const auto v = exponential_sample(20000, 2.0, 3);
  const Cdf c = cdf(v);
  double sup = 0;
  for (std::size_t k = 0; k < c.values.size(); ++k)
    sup = std::max(sup, std::abs(c.probability[k] - (1 - std::exp(-2.0 * c.values[k]))));
  EXPECT_LT(sup, 1.63 / std::sqrt(20000.0));
}

TEST(Normalise, ByMeanAndByReference) {
  const Normalised n = normalise_by_mean({1.0, 2.0, 3.0, 6.0});
  EXPECT_DOUBLE_EQ(n.reference, 3.0);
  EXPECT_DOUBLE_EQ(std::accumulate(n.values.begin(), n.values.end(), 0.0) / 4, 1.0);
  // Compressive node stresses (tension positive) have a negative mean: normalised > 0.
  const Normalised s = normalise_by_mean({-2.0, -4.0});
  EXPECT_DOUBLE_EQ(s.reference, -3.0);
  EXPECT_DOUBLE_EQ(s.values[1], 4.0 / 3.0);
  const Normalised r = normalise_by({1.0, -0.5}, 0.25);
  EXPECT_DOUBLE_EQ(r.values[0], 4.0);
  EXPECT_DOUBLE_EQ(r.values[1], -2.0);
  EXPECT_THROW(normalise_by_mean({}), InputError);
  EXPECT_THROW(normalise_by_mean({1.0, -1.0}), InputError);  // mean cancels
  EXPECT_THROW(normalise_by({1.0}, 0.0), InputError);
  EXPECT_THROW(normalise_by({1.0}, INFINITY), InputError);
}

TEST(Normalise, SplitBySignKeepsMagnitudesOfTensileValues) {
  const SignSplit s = split_by_sign({1.5, -0.5, 0.0, 2.0, -3.0});
  EXPECT_EQ(s.compressive, (std::vector<double>{1.5, 2.0}));
  EXPECT_EQ(s.tensile, (std::vector<double>{0.5, 3.0}));
  EXPECT_EQ(s.zero, 1u);
}

TEST(Select, ByLabelAndTensorComponent) {
  enum class Phase { particle, matrix };
  const std::vector<double> v{1, 2, 3};
  const std::vector<Phase> labels{Phase::matrix, Phase::particle, Phase::matrix};
  EXPECT_EQ(select_where(v, labels, Phase::matrix), (std::vector<double>{1, 3}));
  EXPECT_THROW(select_where(v, std::vector<Phase>{Phase::matrix}, Phase::matrix), InputError);

  Mat<2> s;
  s << 1, 2, 3, 4;
  EXPECT_EQ(tensor_component<2>({s, 2 * s}, 1, 1), (std::vector<double>{4, 8}));
  EXPECT_THROW(tensor_component<2>({s}, 2, 0), InputError);

  ContactNetwork<3> net;
  net.tangential_force = {Vec<3>(3, 4, 0), Vec<3>(0, 0, -2)};
  EXPECT_EQ(tangential_force_magnitudes(net), (std::vector<double>{5, 2}));
}

TEST(ForceFigures, FractionBelowMeanAndTensile) {
  EXPECT_DOUBLE_EQ(fraction_below_mean({1, 2, 3, 10}), 0.75);  // mean 4
  EXPECT_DOUBLE_EQ(fraction_below_mean({2, 2}), 0.0);          // none strictly below
  EXPECT_DOUBLE_EQ(fraction_tensile({1, -1, 0, -2}), 0.5);
  EXPECT_DOUBLE_EQ(fraction_tensile({1, -1, 0, -2}, SignConvention::tension_positive), 0.25);
  EXPECT_THROW(fraction_below_mean({}), InputError);
  EXPECT_THROW(fraction_tensile({}), InputError);
  // Exponential: P(f < ⟨f⟩) = 1 − 1/e; binomial σ = √(p(1−p)/n) ≈ 0.0015 at n = 10^5, 4σ band.
  const auto v = exponential_sample(100000, 0.7, 11);
  EXPECT_NEAR(fraction_below_mean(v), 1 - std::exp(-1.0), 0.006);
}

TEST(ForceFigures, PeakPosition) {
  // Densest bin is [1, 2) with density 3/7 against 2/7 on either side: centre 1.5; the
  // parabola through (0.5, 2), (1.5, 3), (2.5, 2) is symmetric: vertex 1.5.
  const std::vector<double> v{0.5, 0.7, 1.2, 1.4, 1.6, 2.2, 2.9};
  const Histogram h = pdf(v, BinSpec{3, false, 0.0, 3.0});
  EXPECT_DOUBLE_EQ(pdf_peak_position(h), 1.5);
  EXPECT_NEAR(pdf_peak_position(h, PeakEstimate::parabolic), 1.5, 1e-12);
  // Skewed: densities ∝ 1, 3, 2 at centres 0.5, 1.5, 2.5; vertex of the parabola through
  // them: 1.5 + Δ(y2 − y0)/(2(2y1 − y0 − y2)) = 1.5 + 1/6 (exact up to rounding).
  const Histogram skew = pdf({0.5, 1.2, 1.4, 1.6, 2.2, 2.9}, BinSpec{3, false, 0.0, 3.0});
  EXPECT_NEAR(pdf_peak_position(skew, PeakEstimate::parabolic), 1.5 + 1.0 / 6.0, 1e-12);
  // Gaussian N(2, 0.5²), 10^5 values, 21 bins of width 0.2 centred on 0, 0.2, …, 4: the
  // centre bin is densest (its neighbours are 8% lower against ≈1% Poisson scatter), and the
  // parabolic vertex scatters by ≈ 0.007 about 2 (Δ·√2·1%/(2·16%)): band 0.03, ≈ 4σ.
  std::mt19937_64 engine(5);
  std::normal_distribution<double> normal(2.0, 0.5);
  std::vector<double> g(100000);
  for (double& x : g) x = normal(engine);
  const Histogram gh = pdf(g, BinSpec{21, false, -0.1, 4.1});
  EXPECT_NEAR(pdf_peak_position(gh), 2.0, 1e-9);
  EXPECT_NEAR(pdf_peak_position(gh, PeakEstimate::parabolic), 2.0, 0.03);
  // No counts: an error.
  const Histogram empty = pdf({10.0}, BinSpec{3, false, 0.0, 3.0});
  EXPECT_THROW(pdf_peak_position(empty), InputError);
}
