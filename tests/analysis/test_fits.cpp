// Verification of the distribution fits (physics.md §7): each fit recovers the parameters of
// a seeded synthetic sample within 3 of its reported σ (3σ: a correct σ fails by chance in
// 0.3% of seeds, a wrong estimate or a σ too small by half fails), its σ shrinks as 1/√n, and
// the σ it reports matches the scatter of its estimates over independent replicas.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/fits.h"
#include "test_fits_samplers.h"

using namespace forcechain;
using namespace forcechain::analysis;
using namespace forcechain::analysis::testing;

namespace {

void expect_recovered(const FitResult& fit, const std::string& name, double truth) {
  EXPECT_NEAR(fit.value(name), truth, 3 * fit.error(name))
      << fit.method << ": " << name << " = " << fit.value(name) << " ± " << fit.error(name);
  EXPECT_GT(fit.error(name), 0) << fit.method << ": " << name;
}

using Sampler = std::function<std::vector<double>(std::size_t n, std::uint64_t seed)>;
using Fitter = std::function<FitResult(const std::vector<double>&)>;

struct Replicas {
  double mean_sigma = 0, mean_value = 0, sd_value = 0;
};

Replicas replicate(const Sampler& sample, const Fitter& fit, const std::string& name, std::size_t n,
                   int count, std::uint64_t seed) {
  Replicas r;
  std::vector<double> values;
  for (int k = 0; k < count; ++k) {
    const FitResult f = fit(sample(n, seed + std::uint64_t(k)));
    values.push_back(f.value(name));
    r.mean_sigma += f.error(name) / count;
    r.mean_value += f.value(name) / count;
  }
  for (double v : values) r.sd_value += (v - r.mean_value) * (v - r.mean_value);
  r.sd_value = std::sqrt(r.sd_value / (count - 1));
  return r;
}

/// σ(n)/σ(4n) = 2 for a 1/√n uncertainty, and sd(estimates)/mean σ = 1 for a calibrated one.
/// 32 replicas: the σ of a least-squares fit carries a factor √(χ²/dof) (at most: the log-PDF
/// fits clamp it at 1), whose relative scatter at dof ≈ 30 is ≤ 1/√(2·dof) ≈ 0.13 per fit, so
/// the mean σ is known to ≈ 2.3% and the ratio to ≈ 3.3%: band [1.8, 2.2] is 3σ (likelihood
/// fits scatter far less). The sample sd of 32 estimates scatters by
/// 1/√62 ≈ 13%: band [0.6, 1.4] is 3σ.
void expect_root_n(const Sampler& sample, const Fitter& fit, const std::string& name, std::size_t n,
                   std::uint64_t seed) {
  const int count = 32;
  const Replicas small = replicate(sample, fit, name, n, count, seed);
  const Replicas large = replicate(sample, fit, name, 4 * n, count, seed + 1000);
  const double ratio = small.mean_sigma / large.mean_sigma;
  EXPECT_GT(ratio, 1.8) << name;
  EXPECT_LT(ratio, 2.2) << name;
  for (const Replicas& r : {small, large}) {
    EXPECT_GT(r.sd_value / r.mean_sigma, 0.6)
        << name << ": sd " << r.sd_value << " σ " << r.mean_sigma;
    EXPECT_LT(r.sd_value / r.mean_sigma, 1.4)
        << name << ": sd " << r.sd_value << " σ " << r.mean_sigma;
  }
}

}  // namespace

// ---- exponential tail ------------------------------------------------------------------------

TEST(ExponentialTail, MaximumLikelihoodRecoversBeta) {
  // Memoryless: above any threshold the excess is Exp(β) again.
  const double beta = 1.7;
  const auto v = sample_exponential(40000, beta, 101);
  const FitResult fit = fit_exponential_tail_mle(v, 0.5);
  expect_recovered(fit, "beta", beta);
  EXPECT_EQ(fit.method, "exponential_tail_mle");
  EXPECT_EQ(fit.range_min, 0.5);
  EXPECT_GT(fit.range_max, 5.0);
  // ≈ n e^{−β·0.5} values above the threshold (binomial, 5σ ≈ 500).
  EXPECT_NEAR(double(fit.samples), 40000 * std::exp(-beta * 0.5), 500);
  EXPECT_NEAR(fit.error("beta"), fit.value("beta") / std::sqrt(double(fit.samples)), 1e-12);
  EXPECT_TRUE(std::isnan(fit.chi2_per_dof));
}

TEST(ExponentialTail, LeastSquaresOnLogPdfRecoversBeta) {
  const double beta = 1.7;
  const auto v = sample_exponential(40000, beta, 102);
  const FitResult fit = fit_exponential_tail_lsq(v, 0.5);
  expect_recovered(fit, "beta", beta);
  EXPECT_GE(fit.bins, 10u);
  // χ²/dof of a right model: mean 1, sd √(2/dof) ≈ 0.35 at dof ≈ 15: band [0.2, 2.2].
  EXPECT_GT(fit.chi2_per_dof, 0.2);
  EXPECT_LT(fit.chi2_per_dof, 2.2);
  // Amplitude: P(f) = β e^{−βf} for the whole sample (density per all values).
  expect_recovered(fit, "amplitude", beta);
}

TEST(ExponentialTail, UncertaintyShrinksAsRootN) {
  const Sampler sample = [](std::size_t n, std::uint64_t seed) {
    return sample_exponential(n, 1.2, seed);
  };
  expect_root_n(
      sample, [](const auto& v) { return fit_exponential_tail_mle(v, 1.0); }, "beta", 20000, 1);
  LogPdfFitOptions options;
  options.bins = 40;
  expect_root_n(
      sample, [&](const auto& v) { return fit_exponential_tail_lsq(v, 1.0, options); }, "beta",
      20000, 2);
}

// ---- power law ---------------------------------------------------------------------------------

TEST(PowerLaw, MaximumLikelihoodRecoversAlphaOfAnySign) {
  // α = 1 is the λ = 0 special case of the likelihood equation; α < 0 an increasing density.
  std::uint64_t seed = 200;
  for (double alpha : {-0.5, 0.0, 0.4, 1.0, 1.8}) {
    const auto v = sample_power_law(20000, alpha, 0.01, 1.0, ++seed);
    const FitResult given = fit_power_law_mle(v, PowerLawRange{0.01, 1.0});
    expect_recovered(given, "alpha", alpha);
    EXPECT_EQ(given.samples, v.size());
    EXPECT_EQ(given.range_min, 0.01);
    // Default f_min = smallest value: biased by O(1/n), far below σ.
    expect_recovered(fit_power_law_mle(v), "alpha", alpha);
  }
}

TEST(PowerLaw, MaximumLikelihoodUsesOnlyTheWeakRange) {
  // Two-part sample: below f = 1 it is f^(−α) exactly; values above 1 are not used.
  const double alpha = 0.3, beta = 2.0;
  const auto v = sample_two_part(60000, alpha, beta, 250);
  const FitResult fit = fit_power_law_mle(v, PowerLawRange{0.01, 1.0});
  expect_recovered(fit, "alpha", alpha);
  EXPECT_LT(fit.samples, v.size());
  // And the tail above 1 gives β (exponential MLE on the same sample).
  expect_recovered(fit_exponential_tail_mle(v, 1.0), "beta", beta);
}

TEST(PowerLaw, LeastSquaresOnLogLogPdfRecoversAlpha) {
  const double alpha = 0.4;
  const auto v = sample_power_law(50000, alpha, 0.01, 1.0, 300);
  const FitResult fit = fit_power_law_lsq(v, PowerLawRange{0.01, 1.0});
  expect_recovered(fit, "alpha", alpha);
  EXPECT_EQ(fit.bins, 20u);  // every bin holds ≫ 5 values
  // Amplitude of the normalised truncated law: (1 − α)/(1 − 0.01^(1−α)).
  expect_recovered(fit, "amplitude", (1 - alpha) / (1 - std::pow(0.01, 1 - alpha)));
}

TEST(PowerLaw, UncertaintyShrinksAsRootN) {
  const Sampler sample = [](std::size_t n, std::uint64_t seed) {
    return sample_power_law(n, 0.4, 0.01, 1.0, seed);
  };
  const PowerLawRange range{0.01, 1.0};
  expect_root_n(
      sample, [&](const auto& v) { return fit_power_law_mle(v, range); }, "alpha", 20000, 3);
  LogPdfFitOptions options;
  options.bins = 40;
  expect_root_n(
      sample, [&](const auto& v) { return fit_power_law_lsq(v, range, options); }, "alpha", 20000,
      4);
}

// ---- generic two-part form ---------------------------------------------------------------------

namespace {

struct LikelihoodData {
  const std::vector<double>* values;
};

/// −ℓ(α, β) of the two-part form, written directly from the density (independent of the
/// closed form in fits.cpp).
double minus_log_likelihood(const gsl_vector* p, void* params) {
  const auto& v = *static_cast<LikelihoodData*>(params)->values;
  const double alpha = gsl_vector_get(p, 0), beta = gsl_vector_get(p, 1);
  if (!(alpha < 1) || !(beta > 0)) return 1e300;
  double sum = 0;
  for (double f : v) sum += std::log(two_part_density(f, alpha, beta));
  return -sum;
}

}  // namespace

TEST(TwoPart, MaximumLikelihoodRecoversAlphaBetaAndA) {
  // β² = (1 − α)(2 − α): the mean is the crossover, so the relation holds.
  const double alpha = 0.3, beta = std::sqrt((1 - alpha) * (2 - alpha));
  const auto v = sample_two_part(50000, alpha, beta, 400);
  const TwoPartFit fit = fit_two_part_mle(v);
  expect_recovered(fit.fit, "alpha", alpha);
  expect_recovered(fit.fit, "beta", beta);
  expect_recovered(fit.fit, "A", 1 / (1 / (1 - alpha) + 1 / beta));
  EXPECT_TRUE(fit.relation_holds) << fit.relation_mismatch << " ± " << fit.relation_uncertainty;
  EXPECT_LT(fit.relation_mismatch, 3 * fit.relation_uncertainty);
  EXPECT_EQ(fit.fit.samples, v.size());
  EXPECT_GT(std::abs(fit.correlation_alpha_beta), 0.0);
  EXPECT_LT(std::abs(fit.correlation_alpha_beta), 1.0);
}

TEST(TwoPart, RelationFailsWhenTheCrossoverIsNotTheMean) {
  // β = 2.5 against √((1 − α)(2 − α)) = 1.09: mismatch 5.06, σ ≈ 0.1 at n = 20000.
  const auto v = sample_two_part(20000, 0.3, 2.5, 410);
  const TwoPartFit fit = fit_two_part_mle(v);
  expect_recovered(fit.fit, "beta", 2.5);
  EXPECT_FALSE(fit.relation_holds);
  EXPECT_NEAR(fit.relation_mismatch, 2.5 * 2.5 - 0.7 * 1.7, 3 * fit.relation_uncertainty);
}

TEST(TwoPart, ClosedFormIsTheMaximumFoundByGslSimplex) {
  // Independent check of the closed-form maximum: GSL's Nelder–Mead on −ℓ from the density.
  // Simplex size 1e-9 → parameters agree to ≈ 1e-7; band 1e-5.
  const auto v = sample_two_part(5000, -0.2, 1.4, 420);
  const TwoPartFit fit = fit_two_part_mle(v);

  gsl_set_error_handler_off();
  LikelihoodData data{&v};
  gsl_multimin_function function{&minus_log_likelihood, 2, &data};
  gsl_vector* x = gsl_vector_alloc(2);
  gsl_vector* step = gsl_vector_alloc(2);
  gsl_vector_set(x, 0, 0.0);
  gsl_vector_set(x, 1, 1.0);
  gsl_vector_set_all(step, 0.1);
  gsl_multimin_fminimizer* s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
  gsl_multimin_fminimizer_set(s, &function, x, step);
  int status = GSL_CONTINUE;
  for (int k = 0; k < 5000 && status == GSL_CONTINUE; ++k) {
    if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS) break;
    status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-9);
  }
  EXPECT_EQ(status, GSL_SUCCESS);
  EXPECT_NEAR(gsl_vector_get(s->x, 0), fit.fit.value("alpha"), 1e-5);
  EXPECT_NEAR(gsl_vector_get(s->x, 1), fit.fit.value("beta"), 1e-5);
  gsl_multimin_fminimizer_free(s);
  gsl_vector_free(x);
  gsl_vector_free(step);
}

TEST(TwoPart, UncertaintyShrinksAsRootN) {
  const Sampler sample = [](std::size_t n, std::uint64_t seed) {
    return sample_two_part(n, 0.3, 1.5, seed);
  };
  const Fitter fit = [](const auto& v) { return fit_two_part_mle(v).fit; };
  expect_root_n(sample, fit, "alpha", 20000, 5);
  expect_root_n(sample, fit, "beta", 20000, 6);
}

// ---- alternative form --------------------------------------------------------------------------

TEST(AlternativeForm, NonlinearLeastSquaresRecoversABBeta) {
  const double b = 0.6, beta = 1.5;
  const auto v = sample_alternative(100000, b, beta, 500);
  const FitResult fit = fit_alternative_form(v);
  expect_recovered(fit, "a", alternative_normalisation(b, beta));
  expect_recovered(fit, "b", b);
  expect_recovered(fit, "beta", beta);
  EXPECT_EQ(fit.method, "alternative_form_nlls");
  EXPECT_GE(fit.bins, 20u);
  // χ²/dof of the right model: sd √(2/dof) ≈ 0.27 at dof ≈ 27: band [0.3, 2.0].
  EXPECT_GT(fit.chi2_per_dof, 0.3);
  EXPECT_LT(fit.chi2_per_dof, 2.0);
}

TEST(AlternativeForm, LogarithmicBinsAndAGivenStartAgree) {
  // The model is averaged over each bin, so wide logarithmic bins bias nothing either.
  const double b = 0.8, beta = 2.0;
  const auto v = sample_alternative(100000, b, beta, 510);
  AlternativeFitOptions options;
  options.bins = BinSpec{30, true, 0.01, 6.0};
  options.initial = std::array<double, 3>{1.0, 0.5, 1.0};
  const FitResult fit = fit_alternative_form(v, options);
  expect_recovered(fit, "a", alternative_normalisation(b, beta));
  expect_recovered(fit, "b", b);
  expect_recovered(fit, "beta", beta);
  EXPECT_EQ(fit.range_min, 0.01);
  EXPECT_EQ(fit.range_max, 6.0);
}

TEST(AlternativeForm, UncertaintyShrinksAsRootN) {
  const Sampler sample = [](std::size_t n, std::uint64_t seed) {
    return sample_alternative(n, 0.6, 1.5, seed);
  };
  const Fitter fit = [](const auto& v) { return fit_alternative_form(v); };
  expect_root_n(sample, fit, "beta", 20000, 7);
  expect_root_n(sample, fit, "b", 20000, 8);
}
