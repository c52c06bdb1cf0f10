#include "dem/normal_laws.h"

#include <cmath>

#include "dem/law_checks.h"

namespace forcechain::dem {

double linear_damping_ratio(double restitution) {
  detail::check_restitution("linear_damping_ratio", restitution);
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
}

void LinearNormal::reject(double stiffness, double damping) {
  detail::check_positive("LinearNormal", "stiffness", stiffness);
  detail::check_non_negative("LinearNormal", "damping", damping);
  throw InputError("LinearNormal: bad coefficients");  // not reached
}

LinearNormal LinearNormal::from_restitution(double stiffness, double restitution,
                                            double effective_mass) {
  detail::check_positive("LinearNormal", "stiffness", stiffness);
  detail::check_restitution("LinearNormal", restitution);
  detail::check_positive("LinearNormal", "effective mass", effective_mass);
  return LinearNormal(
      stiffness, 2 * linear_damping_ratio(restitution) * std::sqrt(stiffness * effective_mass));
}

HertzMindlin::HertzMindlin(double effective_youngs_modulus, double restitution)
    : youngs_(effective_youngs_modulus), restitution_(restitution) {
  detail::check_positive("HertzMindlin", "effective Young's modulus", effective_youngs_modulus);
  detail::check_restitution("HertzMindlin", restitution);
  damping_ratio_ = linear_damping_ratio(restitution);
}

double HertzMindlin::stiffness(double overlap, double effective_radius) const noexcept {
  if (overlap <= 0) return 0;
  return 2 * youngs_ * std::sqrt(effective_radius * overlap);
}

double HertzMindlin::elastic_force(double overlap, double effective_radius) const noexcept {
  if (overlap <= 0) return 0;
  return 4.0 / 3.0 * youngs_ * std::sqrt(effective_radius * overlap) * overlap;
}

double HertzMindlin::force(double overlap, double approach_speed, double effective_radius,
                           double effective_mass) const noexcept {
  if (overlap <= 0) return 0;
  const double stiff = stiffness(overlap, effective_radius);
  const double damping =
      2 * std::sqrt(5.0 / 6.0) * damping_ratio_ * std::sqrt(stiff * effective_mass);
  const double f = elastic_force(overlap, effective_radius) + damping * approach_speed;
  return f > 0 ? f : 0;
}

LinearNormal::CutCollision LinearNormal::cut_collision(double effective_mass) const {
  const double beta = damping_ / (2 * effective_mass);
  const double omega = std::sqrt(stiffness_ / effective_mass - beta * beta);
  const double tf = (M_PI - std::atan2(2 * beta * omega, omega * omega - beta * beta)) / omega;
  return {tf, -std::exp(-beta * tf) * (std::cos(omega * tf) - beta / omega * std::sin(omega * tf))};
}

}  // namespace forcechain::dem
