#pragma once
// Capillary cohesion in the pendular state (physics.md §5, after Richefeu, El Youssoufi &
// Radjaï 2006). Attractive force of a liquid bridge of volume V_b between particles of radii
// R_i, R_j at gap δ_n (negative when overlapping):
//   κ = 2π γ_s cos θ,  R = √(R_i R_j),
//   δ_max = (1 + θ/2) V_b^(1/3),
//   λ = (c/√2) √((1/R_i + 1/R_j) V_b / max(R_i/R_j, R_j/R_i)),  c = 0.9 by default,
//   f_n^c = −κR (δ_n < 0),  −κR exp(−δ_n/λ) (0 ≤ δ_n ≤ δ_max),  0 (δ_n > δ_max).
// Forces follow physics.md: compressive > 0, so f_n^c ≤ 0; the total normal force of a wet
// contact is the repulsive law's plus this one. The formulas are those of spheres; in 2D the
// disks are treated as spheres moving in a plane (forces in N, volumes in m³), as for Hertz.
// Walls are outside §5 (R is undefined for R_j = ∞): pass an explicit radius for them.
#include <cstddef>
#include <vector>

#include "dem/contact_geometry.h"

namespace forcechain::dem {

class CapillaryLaw {
 public:
  /// γ_s [N/m] > 0; θ [rad] in [0, π/2] (perfect wetting 0 by default); c > 0.
  explicit CapillaryLaw(double surface_tension, double contact_angle = 0,
                        double shape_coefficient = 0.9);

  double surface_tension() const noexcept { return surface_tension_; }
  double contact_angle() const noexcept { return contact_angle_; }
  double shape_coefficient() const noexcept { return shape_coefficient_; }

  double kappa() const noexcept { return kappa_; }  // κ = 2π γ_s cos θ [N/m]
  /// δ_max = (1 + θ/2) V_b^(1/3) [m].
  double debonding_distance(double volume) const noexcept;
  /// λ [m].
  double decay_length(double radius_i, double radius_j, double volume) const noexcept;
  /// f_n^c [N] ≤ 0 at gap δ_n [m].
  double force(double gap, double radius_i, double radius_j, double volume) const noexcept;
  template <int dim>
  double force(const ContactGeometry<dim>& g, double volume) const noexcept {
    return force(g.gap(), g.radius_i, g.radius_j, volume);
  }

 private:
  double surface_tension_, contact_angle_, shape_coefficient_, kappa_;
};

/// The reduced diameter 2 R_i R_j/(R_i + R_j) that weights the liquid shares.
double reduced_diameter(double radius_i, double radius_j) noexcept;

/// Liquid volume [m³] of a gravimetric water content w = m_liquid/m_solid.
double liquid_volume_from_water_content(double water_content, double solid_mass,
                                        double liquid_density = 1000);

/// One candidate pair of the liquid distribution (a neighbour pair from the search),
/// with its bridge state carried across calls.
struct LiquidBridge {
  double radius_i = 0, radius_j = 0;  // [m]
  double gap = 0;                     // δ_n [m], negative overlapping
  double volume = 0;                  // V_b [m³] (0 without a bridge)
  bool bridged = false;
};

enum class BridgeFormation {
  /// Initial wetting: every pair within its debonding distance (contacts included) gets a
  /// bridge.
  within_debonding_distance,
  /// During a run: existing bridges persist up to δ_max, new ones form on contact only
  /// (the hysteresis of real bridges: formed at contact, ruptured at δ_max).
  at_contact,
};

struct LiquidBalance {
  double total_volume = 0;    // the liquid given [m³]
  double bridged_volume = 0;  // Σ V_b over the bridges
  double free_volume = 0;     // liquid with no bridge to go to (only when there is none)
  std::size_t bridges = 0, formed = 0, ruptured = 0;
};

/// Shares `total_volume` among the eligible pairs in proportion to their reduced diameters,
/// V_b = V_total d*_b / Σ d*, and updates `pairs` (volume, bridged). Eligible: a contact
/// (δ_n ≤ 0), or a bridge (existing, or in `within_debonding_distance` mode possible) whose
/// gap stays within the debonding distance of the volume it would hold. Since δ_max depends
/// on that share, the pairs beyond it are dropped (ruptured, if they had a bridge) and the
/// liquid is shared again among the rest until every bridge left holds (dropping pairs only
/// enlarges the others' shares and δ_max, so this ends). The liquid is conserved:
/// bridged_volume + free_volume = total_volume. InputError for a negative volume or radius.
LiquidBalance distribute_liquid(std::vector<LiquidBridge>& pairs, double total_volume,
                                const CapillaryLaw& law, BridgeFormation formation);

}  // namespace forcechain::dem
