#include "dem/capillary.h"

#include <algorithm>
#include <cmath>

#include "dem/law_checks.h"

namespace forcechain::dem {

CapillaryLaw::CapillaryLaw(double surface_tension, double contact_angle, double shape_coefficient)
    : surface_tension_(surface_tension),
      contact_angle_(contact_angle),
      shape_coefficient_(shape_coefficient) {
  detail::check_positive("CapillaryLaw", "surface tension", surface_tension);
  detail::check(std::isfinite(contact_angle) && contact_angle >= 0 && contact_angle <= M_PI / 2,
                "CapillaryLaw", "contact angle", contact_angle, "must lie in [0, pi/2] rad");
  detail::check_positive("CapillaryLaw", "shape coefficient", shape_coefficient);
  kappa_ = 2 * M_PI * surface_tension * std::cos(contact_angle);
}

double CapillaryLaw::debonding_distance(double volume) const noexcept {
  return (1 + contact_angle_ / 2) * std::cbrt(volume);
}

double CapillaryLaw::decay_length(double radius_i, double radius_j, double volume) const noexcept {
  const double ratio = std::max(radius_i / radius_j, radius_j / radius_i);
  return shape_coefficient_ / std::sqrt(2.0) *
         std::sqrt((1 / radius_i + 1 / radius_j) * volume / ratio);
}

double CapillaryLaw::force(double gap, double radius_i, double radius_j,
                           double volume) const noexcept {
  const double f0 = -kappa_ * std::sqrt(radius_i * radius_j);
  if (gap <= 0) return f0;  // δ_n = 0 gives exp(0) = 1 in the middle branch: continuous
  if (gap > debonding_distance(volume)) return 0;
  return f0 * std::exp(-gap / decay_length(radius_i, radius_j, volume));
}

double reduced_diameter(double radius_i, double radius_j) noexcept {
  return 2 * radius_i * radius_j / (radius_i + radius_j);
}

double liquid_volume_from_water_content(double water_content, double solid_mass,
                                        double liquid_density) {
  detail::check_non_negative("liquid_volume_from_water_content", "water content", water_content);
  detail::check_non_negative("liquid_volume_from_water_content", "solid mass", solid_mass);
  detail::check_positive("liquid_volume_from_water_content", "liquid density", liquid_density);
  return water_content * solid_mass / liquid_density;
}

LiquidBalance distribute_liquid(std::vector<LiquidBridge>& pairs, double total_volume,
                                const CapillaryLaw& law, BridgeFormation formation) {
  detail::check_non_negative("distribute_liquid", "total liquid volume", total_volume);
  std::vector<char> eligible(pairs.size(), 0);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const LiquidBridge& b = pairs[p];
    detail::check_positive("distribute_liquid", "radius_i of pair " + std::to_string(p),
                           b.radius_i);
    detail::check_positive("distribute_liquid", "radius_j of pair " + std::to_string(p),
                           b.radius_j);
    detail::check(!std::isnan(b.gap), "distribute_liquid", "gap of pair " + std::to_string(p),
                  b.gap, "must be a number");
    eligible[p] = b.gap <= 0 || b.bridged ||
                  (formation == BridgeFormation::within_debonding_distance && std::isfinite(b.gap));
  }

  // Share, drop the pairs beyond the debonding distance of their share, share again.
  double share = 0;  // V_total / Σ d*
  for (bool dropped = true; dropped;) {
    double sum = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (eligible[p]) sum += reduced_diameter(pairs[p].radius_i, pairs[p].radius_j);
    share = sum > 0 ? total_volume / sum : 0;
    dropped = false;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (!eligible[p] || pairs[p].gap <= 0) continue;
      const double v = share * reduced_diameter(pairs[p].radius_i, pairs[p].radius_j);
      if (pairs[p].gap > law.debonding_distance(v)) {
        eligible[p] = 0;
        dropped = true;
      }
    }
  }

  LiquidBalance balance;
  balance.total_volume = total_volume;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    LiquidBridge& b = pairs[p];
    const bool had = b.bridged;
    b.bridged = eligible[p] && total_volume > 0;
    b.volume = b.bridged ? share * reduced_diameter(b.radius_i, b.radius_j) : 0;
    balance.bridged_volume += b.volume;
    balance.bridges += b.bridged;
    balance.formed += b.bridged && !had;
    balance.ruptured += had && !b.bridged;
  }
  balance.free_volume = balance.bridges ? 0 : total_volume;
  return balance;
}

}  // namespace forcechain::dem
