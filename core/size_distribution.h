#pragma once
// Particle size distributions (physics.md §1).
#include <string>

#include "core/random.h"

namespace forcechain {

enum class SizeDistributionKind {
  monodisperse,
  uniform_by_volume,  // equal particle volume per size class: number density ∝ d^-dim
  uniform_by_number,  // number density constant in d
};

struct SizeDistribution {
  SizeDistributionKind kind = SizeDistributionKind::uniform_by_volume;
  double d_min = 1;  // [m]
  double d_max = 1;  // [m]

  /// Size span s = (d_max − d_min)/(d_max + d_min).
  double size_span() const { return (d_max - d_min) / (d_max + d_min); }
  /// d_max and d_min from the mean diameter and the span.
  static SizeDistribution from_span(SizeDistributionKind kind, double d_mean, double span);

  /// One diameter drawn from the distribution, for the given dimension (the volume weight
  /// depends on it).
  double sample_diameter(int dim, RandomStream& random) const;
  /// Number-weighted mean diameter ⟨d⟩ and ⟨d^dim⟩ of the distribution.
  double mean_diameter(int dim) const;
  double mean_diameter_power(int dim, int power) const;
};

SizeDistributionKind parse_size_distribution_kind(const std::string& name);
std::string to_string(SizeDistributionKind kind);

}  // namespace forcechain
