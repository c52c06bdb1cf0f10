#pragma once
// Cohesive bonds inside MD runs (physics.md §3): the bond law of dem/cohesive_bond.h applied
// to a fixed set of particle pairs, as an MdInteraction. An intact bond carries tension and
// compression itself, so the contact laws of its pair are suspended (suspended_contacts());
// when it breaks the pair goes back to them at the next force evaluation.
//
// Per bond and force evaluation: the branch b to the nearest image of j (Lees–Edwards
// included), the relative velocity v_j − v_i + L b (MdView: velocities are fluctuations about
// the cell's affine field), pair_geometry, CohesiveBond::force; the force f on i at the
// contact point (−f on j), the levers' moments plus the bond's bending/twisting moment M on i
// (−M on j), and f ⊗ b into the stress moment.
//
// Stiffness per bond. BondLaw gives k_n, k_t, k_b, k_w and the strengths. With a reference
// radius R_ref > 0 they are scaled by geometric similarity with the pair's reduced radius
// R* = R_i R_j/(R_i + R_j), s = R*/R_ref: a bond of width ∝ R* and length ∝ R* of one
// material (E A/L, E I/L, σ A, σ I/w) gives
//   k_n, k_t ∝ s^(dim−2),  k_b, k_w ∝ s^dim,  tensile and shear strength ∝ s^(dim−1),
//   bending strength ∝ s^dim
// (2D: per unit thickness, so k_n does not depend on the size). R_ref = 0: every bond has
// the given law.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "dem/cohesive_bond.h"
#include "dem/md_interaction.h"

namespace forcechain::dem {

struct BondLaw {
  BondStiffness stiffness;      // k_n > 0 [N/m], k_t [N/m], k_b, k_w [N·m/rad]
  BondStrength strength;        // +∞ each by default: unbreakable
  double reference_radius = 0;  // R_ref [m]: > 0 scales each bond by R*/R_ref (above)
};

/// The law of one bond between radii R_i and R_j under `law` (scaled as above).
template <int dim>
CohesiveBond bond_law(const BondLaw& law, double radius_i, double radius_j);

template <int dim>
class CohesiveBonds : public MdInteraction<dim> {
 public:
  /// One bond, its history and what it did at the last force evaluation.
  struct Bond {
    int i, j;  // i < j
    CohesiveBond law;
    BondState<dim> state;
    BondForce<dim> force;                // on i at the last evaluation (zero when broken)
    double overlap = 0;                  // δ at the last evaluation [m]
    Vec<dim> point = Vec<dim>::Zero();   // contact point at the last evaluation [m]
    Vec<dim> branch = Vec<dim>::Zero();  // c_j − c_i, nearest image [m]
  };

  /// Bonds every pair whose gap is at most formation_tolerance·R* (R* = R_i R_j/(R_i + R_j);
  /// overlapping pairs always), at rest in the present configuration (CohesiveBond::form).
  /// Candidates come from a NeighbourList (O(N)), so periodic extents must be at least
  /// 2·(2 r_max + skin) with skin ≈ formation_tolerance·r_max. positions and radii as in
  /// the MdSystem (particles().position, .radius), box and offset its box() and
  /// lees_edwards_offset(). InputError for a negative tolerance, mismatched sizes, a bad law.
  CohesiveBonds(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
                const Box<dim>& box, double lees_edwards_offset, const BondLaw& law,
                double formation_tolerance);

  /// Bonds exactly these pairs (any order of i and j; a gap is allowed: the bond is formed
  /// at its present length), e.g. the contacts of a lattice network. InputError for an
  /// index outside the particles, i = j, or a pair given twice.
  CohesiveBonds(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
                const Box<dim>& box, double lees_edwards_offset, const BondLaw& law,
                std::vector<std::pair<int, int>> pairs);

  std::string name() const override { return "cohesive bonds"; }
  Mat<dim> add_forces(const MdView<dim>& view, std::vector<Vec<dim>>& force,
                      std::vector<AngularVec<dim>>& torque) override;
  /// The intact bonds' pairs, sorted.
  const std::vector<std::pair<int, int>>& suspended_contacts() const override {
    return intact_pairs_;
  }
  std::size_t suspended_revision() const override { return revision_; }
  /// Σ ½k_n(δ − δ_0)² + |f_t|²/(2k_t) + |M_b|²/(2k_b) + M_w²/(2k_w) over the intact bonds,
  /// at the last force evaluation [J].
  double energy() const override;
  /// Intact bonds as ContactKind::cohesive_bond, force on i −f_n n + f_t.
  void add_to_network(ContactNetwork<dim>& network) const override;
  /// bonds, bonds_intact, bonds_broken, bond_energy.
  std::vector<std::pair<std::string, double>> figures() const override;
  std::vector<double> state() const override;
  /// The bonded pairs recorded in a state() (for a restart: build the bonds from these
  /// pairs, then set_state). InputError for a state of the wrong shape.
  static std::vector<std::pair<int, int>> pairs_of_state(const std::vector<double>& state);
  void set_state(const std::vector<double>& state) override;

  const std::vector<Bond>& bonds() const { return bonds_; }
  std::size_t intact() const { return intact_pairs_.size(); }
  std::size_t broken() const { return bonds_.size() - intact_pairs_.size(); }

 private:
  void form(const std::vector<Vec<dim>>& positions, const std::vector<double>& radii,
            const Box<dim>& box, double lees_edwards_offset, const BondLaw& law,
            std::vector<std::pair<int, int>> pairs);
  void collect_intact();

  std::vector<Bond> bonds_;  // sorted by (i, j)
  std::vector<std::pair<int, int>> intact_pairs_;
  std::size_t revision_ = 0;
};

}  // namespace forcechain::dem
