#pragma once
// Capillary bridges inside MD runs (physics.md §5, pendular state): the CapillaryLaw of
// dem/capillary.h on the pairs that hold liquid, as an MdInteraction, with the liquid shared
// by distribute_liquid and conserved.
//
// Bridges. At construction every pair within the debonding distance of its share gets a
// bridge (BridgeFormation::within_debonding_distance: initial wetting). During the run a
// bridge persists while its gap stays within δ_max(V_b) and ruptures beyond; a new one forms
// when a pair comes into contact (BridgeFormation::at_contact). Whenever the set of bridges
// changes the whole liquid is shared again among the bridges and contacts in proportion to
// their reduced diameters (distribute_liquid; a share that no longer reaches its gap ruptures
// that bridge too), so that Σ V_b + free liquid = the liquid given. Between changes the
// volumes stay as they are: the redistribution, O(candidates), runs only when the set
// changes. With no bridge left the liquid is free (liquid_volume_free).
//
// Force of a bridge: f_n^c(δ_n, V_b) ≤ 0 (attraction) along the normal at the contact point
// c_i + (R_i − δ/2) n, added to the contact law's repulsion (the contact law is not
// suspended); no tangential part, so no torque. f ⊗ b goes into the stress moment.
//
// Candidates. The class keeps its own NeighbourList of the pairs with gap below
// reach + skin, rebuilt when a pair not listed may have come within the reach (the list is
// built with the radii grown by reach/2). The reach is the largest gap a bridge may span:
// the debonding distance of the whole liquid on one bridge, (1 + θ/2) V^(1/3), or less when
// max_reach is set (a bridge beyond the reach ruptures as if beyond δ_max). Periodic extents
// must be at least 2·(2 r_max + reach + skin).
//
// Energy. The force derives from the potential U(δ_n) = f_0 λ (e^(−δ_n/λ) − e^(−δ_c/λ)) for
// 0 ≤ δ_n ≤ δ_c, U(0) − f_0 δ_n for δ_n < 0, 0 beyond (f_0 = −κR, δ_c = min(δ_max, reach)):
// energy() returns Σ U ≤ 0 over the bridges, which with the kinetic and elastic energies is
// conserved while the bridges and their volumes do not change (U is continuous at δ_c, so
// the rupture of the last bridge conserves it too; forming a bridge or sharing the liquid
// again does not).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "dem/capillary.h"
#include "dem/md_interaction.h"
#include "dem/neighbour_search.h"

namespace forcechain::dem {

struct CapillaryParameters {
  /// Largest gap a bridge may span [m]; 0: the debonding distance of the whole liquid on one
  /// bridge, (1 + θ/2) V^(1/3). A smaller value keeps the candidate list short.
  double max_reach = 0;
  /// Verlet margin of the candidate list [m]; 0: 0.2 r_min.
  double skin = 0;
};

template <int dim>
class CapillaryBridges : public MdInteraction<dim> {
 public:
  /// One liquid bridge, keyed by its pair (nearest image of j), and what it did at the last
  /// force evaluation.
  struct Bridge {
    int i, j;                            // i < j
    double volume = 0;                   // V_b [m³]
    double normal_force = 0;             // f_n^c ≤ 0 [N]
    double gap = 0;                      // δ_n [m]
    Vec<dim> point = Vec<dim>::Zero();   // contact point [m]
    Vec<dim> normal = Vec<dim>::Zero();  // unit, i → j
    Vec<dim> branch = Vec<dim>::Zero();  // c_j − c_i [m]
    // Of V_b, kept while it does not change (not part of state()): the gap it holds to,
    // min(δ_max(V_b), reach) [m], f_0 = −κ √(R_i R_j) [N] and the decay length λ [m].
    double hold = 0, contact_force = 0, decay_length = 0;
  };

  /// positions and radii as in the MdSystem (particles().position, .radius), box and
  /// offset its box() and lees_edwards_offset(); liquid_volume [m³] ≥ 0 the whole liquid,
  /// e.g. liquid_volume_from_water_content(w, Σ m). Wets the pairs at once (initial
  /// wetting). InputError for a negative volume, mismatched sizes, a negative reach or skin,
  /// a periodic extent below 2·(2 r_max + reach + skin).
  CapillaryBridges(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
                   const Box<dim>& box, double lees_edwards_offset, const CapillaryLaw& law,
                   double liquid_volume, const CapillaryParameters& parameters = {});

  std::string name() const override { return "capillary bridges"; }
  /// dt = 0 evaluates the present bridges without forming or rupturing any.
  Mat<dim> add_forces(const MdView<dim>& view, std::vector<Vec<dim>>& force,
                      std::vector<AngularVec<dim>>& torque) override;
  /// Σ U over the bridges (≤ 0, see above) [J].
  double energy() const override;
  /// Bridges as ContactKind::capillary_bridge with their force (normal force f_n^c ≤ 0).
  void add_to_network(ContactNetwork<dim>& network) const override;
  /// liquid_volume_total, liquid_volume_bridged, liquid_volume_free, bridges,
  /// bridges_initial (formed by the initial wetting), bridges_formed and bridges_ruptured
  /// (since then), liquid_redistributions, capillary_energy.
  std::vector<std::pair<std::string, double>> figures() const override;
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;

  const CapillaryLaw& law() const { return law_; }
  double liquid_volume() const { return liquid_volume_; }
  double reach() const { return reach_; }
  /// Sorted by (i, j).
  const std::vector<Bridge>& bridges() const { return bridges_; }
  double bridged_volume() const { return bridged_volume_; }
  double free_volume() const { return free_volume_; }
  std::size_t formed() const { return formed_; }
  std::size_t ruptured() const { return ruptured_; }
  std::size_t redistributions() const { return redistributions_; }
  const NeighbourList<dim>& candidates() const { return list_; }

 private:
  void update_candidates(const std::vector<Vec<dim>>& positions, const Box<dim>& box,
                         double offset);
  /// Shares the liquid over the candidates; `missing` bridges were not among them.
  void redistribute(BridgeFormation formation, std::size_t missing);
  /// Sets V_b and what follows from it (hold, contact_force, decay_length).
  void set_volume(Bridge& b, double volume) const;
  /// The bridge held by candidate k: gap, normal, branch, contact point and force from the
  /// candidate's geometry of this evaluation.
  Bridge& update_bridge(std::size_t k, const std::vector<Vec<dim>>& positions);

  CapillaryLaw law_;
  double liquid_volume_;
  double reach_ = 0;
  std::vector<double> radius_, grown_radius_;  // R, R + reach/2 (the list's)
  NeighbourList<dim> list_;
  bool list_built_ = false;
  std::vector<Bridge> bridges_;  // sorted by (i, j)
  double bridged_volume_ = 0, free_volume_ = 0;
  std::size_t initial_ = 0, formed_ = 0, ruptured_ = 0, redistributions_ = 0;
  // Per candidate pair at the current evaluation (scratch, parallel to list_.pairs()).
  std::vector<double> gap_;
  std::vector<Vec<dim>> branch_;
  std::vector<long> held_;  // index into bridges_, −1: none
  std::vector<LiquidBridge> liquid_;
};

}  // namespace forcechain::dem
