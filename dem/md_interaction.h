#pragma once
// Pair interactions of MD beyond the contact laws (cohesive bonds, capillary bridges): each
// is a small class the MdSystem calls once per force evaluation with a narrow, read-only view
// of the particles and the cell (style.md: never a pointer to the whole simulation). It adds
// its forces and torques, and reports what the system's stress, energy, network and
// checkpoints need.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/contact_network.h"
#include "core/vec.h"
#include "dem/contact_geometry.h"

namespace forcechain::dem {

/// Read-only view of the particles and the cell at a force evaluation. Velocities are the
/// fluctuations about the cell's affine field u(x) = L x: the velocity of j relative to i at
/// branch b (nearest image) is v_j − v_i + L b.
template <int dim>
struct MdView {
  const std::vector<Vec<dim>>& position;
  const std::vector<Vec<dim>>& velocity;
  const std::vector<AngularVec<dim>>& angular_velocity;
  const std::vector<double>& radius;
  const std::vector<double>& mass;
  const Box<dim>& box;
  double lees_edwards_offset;
  const Mat<dim>& velocity_gradient;
  double dt;  // 0: evaluate without advancing any history
};

/// Branch c_j − c_i to the nearest periodic image of j (Lees–Edwards offset along x for the
/// images across the y faces). For interactions whose reach is below half the cell.
template <int dim>
Vec<dim> nearest_image_branch(const Vec<dim>& center_i, const Vec<dim>& center_j,
                              const Box<dim>& box, double lees_edwards_offset);

template <int dim>
class MdInteraction {
 public:
  virtual ~MdInteraction() = default;
  virtual std::string name() const = 0;

  /// Adds the forces and torques on the particles; returns Σ f_on_i ⊗ b_ij over its pairs
  /// (the pairs' share of Σ_i V_i σ_i, Love–Weber).
  virtual Mat<dim> add_forces(const MdView<dim>& view, std::vector<Vec<dim>>& force,
                              std::vector<AngularVec<dim>>& torque) = 0;

  /// Pairs (i < j, sorted) whose contact laws are suspended while this interaction holds
  /// them (an intact cohesive bond carries compression itself), and a counter that changes
  /// whenever that set changes.
  virtual const std::vector<std::pair<int, int>>& suspended_contacts() const {
    static const std::vector<std::pair<int, int>> none;
    return none;
  }
  virtual std::size_t suspended_revision() const { return 0; }

  /// Elastic energy stored [J] (0 when it is not a function of the state).
  virtual double energy() const { return 0; }
  /// Appends its current pairs to the network (kind cohesive_bond, capillary_bridge).
  virtual void add_to_network(ContactNetwork<dim>& network) const { (void)network; }
  /// Figures for the summary ("bonds_broken", "liquid_volume", ...).
  virtual std::vector<std::pair<std::string, double>> figures() const { return {}; }

  /// Flat state for checkpoints (indices stored as doubles, exact below 2^53):
  /// set_state(state()) restores it exactly. InputError for a state of the wrong shape.
  virtual std::vector<double> state() const = 0;
  virtual void set_state(const std::vector<double>& state) = 0;
};

}  // namespace forcechain::dem
