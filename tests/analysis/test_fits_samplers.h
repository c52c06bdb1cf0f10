#pragma once
// Seeded samplers of the distributions of physics.md §7, for the fit tests: inverse CDF where
// it is closed, rejection otherwise. std::mt19937_64 so that every run draws the same values.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace forcechain::analysis::testing {

/// P(f) = β e^{−β(f − shift)}, f > shift.
inline std::vector<double> sample_exponential(std::size_t n, double beta, std::uint64_t seed,
                                              double shift = 0) {
  std::mt19937_64 engine(seed);
  std::exponential_distribution<double> exponential(beta);
  std::vector<double> v(n);
  for (double& x : v) x = shift + exponential(engine);
  return v;
}

/// P(f) ∝ f^(−α) on [a, b], any α: with λ = 1 − α, t = ln f − ln a has density ∝ e^{λt} on
/// [0, L = ln(b/a)]; inverse CDF t = ln(1 + U (e^{λL} − 1))/λ (t = U L at λ = 0).
inline std::vector<double> sample_power_law(std::size_t n, double alpha, double a, double b,
                                            std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double lambda = 1 - alpha, L = std::log(b / a);
  std::vector<double> v(n);
  for (double& x : v) {
    const double u = uniform(engine);
    const double t = lambda == 0 ? u * L : std::log1p(u * std::expm1(lambda * L)) / lambda;
    x = a * std::exp(t);
  }
  return v;
}

/// Generic two-part form with crossover 1: weak part (probability A/(1 − α)) has CDF f^{1−α}
/// on (0, 1), strong part is 1 + Exp(β).
inline std::vector<double> sample_two_part(std::size_t n, double alpha, double beta,
                                           std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::exponential_distribution<double> exponential(beta);
  const double A = 1 / (1 / (1 - alpha) + 1 / beta);
  const double weak = A / (1 - alpha);
  std::vector<double> v(n);
  for (double& x : v) {
    if (uniform(engine) < weak) {
      double u;
      do u = uniform(engine);
      while (u == 0);  // f = 0 has ln f = −∞
      x = std::pow(u, 1 / (1 - alpha));
    } else {
      x = 1 + exponential(engine);
    }
  }
  return v;
}

/// P(f) = a (1 − b e^{−f²}) e^{−βf} on f ≥ 0, 0 ≤ b ≤ 1: rejection from Exp(β), accepting
/// with probability 1 − b e^{−f²}.
inline std::vector<double> sample_alternative(std::size_t n, double b, double beta,
                                              std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::exponential_distribution<double> exponential(beta);
  std::vector<double> v;
  v.reserve(n);
  while (v.size() < n) {
    const double f = exponential(engine);
    if (uniform(engine) < 1 - b * std::exp(-f * f)) v.push_back(f);
  }
  return v;
}

/// The normalisation a of the alternative form: 1/a = 1/β − b e^{β²/4} (√π/2) erfc(β/2).
inline double alternative_normalisation(double b, double beta) {
  return 1 /
         (1 / beta - b * std::exp(beta * beta / 4) * 0.5 * std::sqrt(M_PI) * std::erfc(beta / 2));
}

}  // namespace forcechain::analysis::testing
