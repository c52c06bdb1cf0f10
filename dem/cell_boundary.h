#pragma once
// The cell and boundary of a granular sample (physics.md §3: rigid planar walls, stress- or
// strain-controlled; deformable periodic cells, Lees–Edwards in 2D shear), advanced alike by
// every method that moves the particles (MD's MdSystem, CD): the box, the walls and the
// velocities the protocols' servos give them, the cell's velocity gradient and offset, and the
// platen particles clamped to a wall. Its state is plain data (CellState, core/md_state.h),
// which checkpoints store as a group of their own.
//
// Kinematics of one step dt (after the method's drift of the centres, x += dt v):
//   walls       p_w ← p_w + dt v_w (translation only);
//   cell, L ≠ 0 c ← c + dt L (c − c_mid) for every centre, extents L_d ← L_d (1 + dt L_dd)
//               about the cell's middle, offset Δ ← Δ + dt γ̇ L_y (γ̇ = L_xy);
// velocities stay the fluctuations about u = L (x − c_mid), so a contact sees v_j − v_i + L b.
// A clamped particle (ParticleState::clamp) moves with its wall along the wall's normal and
// does not rotate: hold_clamped() before a step's kicks, take_clamped_loads() after the forces
// (the wall takes the force along its normal and the torque).
#include <array>
#include <string>
#include <vector>

#include "core/md_state.h"

namespace forcechain::dem {

using forcechain::CellState;

template <int dim>
class CellBoundary {
 public:
  CellBoundary() = default;
  /// `method` names the stage in messages ("md", "cd"). The walls are the method's to
  /// validate (PlaneWall::validate against its material table).
  CellBoundary(const Box<dim>& box, std::vector<PlaneWall<dim>> walls, std::string method = "md");

  const Box<dim>& box() const { return state_.box; }
  std::vector<PlaneWall<dim>>& walls() { return state_.walls; }
  const std::vector<PlaneWall<dim>>& walls() const { return state_.walls; }
  const Mat<dim>& velocity_gradient() const { return state_.velocity_gradient; }
  double lees_edwards_offset() const { return state_.lees_edwards_offset; }
  bool deforming() const { return !state_.velocity_gradient.isZero(0); }
  Vec<dim> middle() const { return 0.5 * (state_.box.min + state_.box.max); }

  /// Velocity gradient L [1/s] of the cell: diagonal entries stretch periodic extents
  /// (L_dd < 0 compresses); L(0, 1) = γ̇ shears x along y (Lees–Edwards; x and y periodic).
  /// InputError for an entry on a non-periodic axis or another off-diagonal entry.
  void set_velocity_gradient(const Mat<dim>& velocity_gradient);

  /// One step's motion of the walls and the cell (the file's comment). Returns true when the
  /// cell deformed: the affine map can overflow, the caller checks the centres then.
  bool advance(double dt, std::vector<Vec<dim>>& centres);

  /// Moves a centre into the cell on its periodic axes (y first: crossing the y faces slides x
  /// by the offset); returns by how many cell lengths it moved per axis (the branch
  /// c_j + S(image) − c_i is unchanged when image' = image + s_j − s_i).
  std::array<int, dim> wrap(Vec<dim>& centre) const;

  /// InputError naming the particle clamped to a wall that does not exist.
  void check_clamps(const std::vector<int>& clamp) const;
  /// Clamped particles take the normal velocity of their wall and stop spinning.
  void hold_clamped(ParticleState<dim>& particles) const;
  /// Platen particles: their wall takes the force along its normal (added to the wall's
  /// resultant) and the torque, as if applied where the normal through the centre meets the
  /// plane. Adds that force's share of Σ f ⊗ lever to `moment`, |f| to `force_sum` and one
  /// to `count` per platen particle (they count with the wall contacts).
  void take_clamped_loads(ParticleState<dim>& particles, Mat<dim>& moment, double& force_sum,
                          int& count);

  const CellState<dim>& state() const { return state_; }
  /// The state of a checkpoint: its velocity gradient checked as set_velocity_gradient does.
  void set_state(const CellState<dim>& state);

 private:
  CellState<dim> state_;
  std::string method_ = "md";
};

}  // namespace forcechain::dem
