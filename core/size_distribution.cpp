#include "core/size_distribution.h"

#include <cmath>

#include "core/errors.h"

namespace forcechain {

SizeDistribution SizeDistribution::from_span(SizeDistributionKind kind, double d_mean,
                                             double span) {
  require_input(span >= 0 && span < 1, "size span " + std::to_string(span) + " outside [0, 1)");
  // d_mean here is (d_min + d_max)/2, the centre of the range.
  return SizeDistribution{kind, d_mean * (1 - span), d_mean * (1 + span)};
}

double SizeDistribution::sample_diameter(int dim, RandomStream& random) const {
  const double u = random.uniform();
  if (kind == SizeDistributionKind::monodisperse || d_max <= d_min) return d_max;
  if (kind == SizeDistributionKind::uniform_by_number) return d_min + u * (d_max - d_min);
  // Inverse CDF of P(d) ∝ d^-dim on [d_min, d_max].
  if (dim == 1) return d_min * std::pow(d_max / d_min, u);
  const double a = std::pow(d_min, 1 - dim), b = std::pow(d_max, 1 - dim);
  return std::pow(a + u * (b - a), 1.0 / (1 - dim));
}

double SizeDistribution::mean_diameter_power(int dim, int power) const {
  if (kind == SizeDistributionKind::monodisperse || d_max <= d_min) return std::pow(d_max, power);
  if (kind == SizeDistributionKind::uniform_by_number)
    return (std::pow(d_max, power + 1) - std::pow(d_min, power + 1)) /
           ((power + 1) * (d_max - d_min));
  // ∫ d^(power−dim) / ∫ d^(−dim), with logarithms where an exponent is −1.
  auto integral = [&](int e) {
    return e == -1 ? std::log(d_max / d_min)
                   : (std::pow(d_max, e + 1) - std::pow(d_min, e + 1)) / (e + 1);
  };
  return integral(power - dim) / integral(-dim);
}

double SizeDistribution::mean_diameter(int dim) const { return mean_diameter_power(dim, 1); }

SizeDistributionKind parse_size_distribution_kind(const std::string& name) {
  if (name == "monodisperse") return SizeDistributionKind::monodisperse;
  if (name == "uniform by volume") return SizeDistributionKind::uniform_by_volume;
  if (name == "uniform by number") return SizeDistributionKind::uniform_by_number;
  throw InputError("size distribution \"" + name +
                   "\": expected monodisperse, uniform by volume or uniform by number");
}

std::string to_string(SizeDistributionKind kind) {
  switch (kind) {
    case SizeDistributionKind::monodisperse:
      return "monodisperse";
    case SizeDistributionKind::uniform_by_volume:
      return "uniform by volume";
    case SizeDistributionKind::uniform_by_number:
      return "uniform by number";
  }
  return "?";
}

}  // namespace forcechain
