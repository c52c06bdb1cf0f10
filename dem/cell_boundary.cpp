#include "dem/cell_boundary.h"

#include <cmath>
#include <utility>

#include "core/errors.h"

namespace forcechain::dem {

template <int dim>
CellBoundary<dim>::CellBoundary(const Box<dim>& box, std::vector<PlaneWall<dim>> walls,
                                std::string method)
    : method_(std::move(method)) {
  state_.box = box;
  state_.walls = std::move(walls);
}

template <int dim>
void CellBoundary<dim>::set_velocity_gradient(const Mat<dim>& L) {
  require_input(L.allFinite(), method_ + ": non-finite velocity gradient of the cell");
  const Box<dim>& box = state_.box;
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b) {
      if (L(a, b) == 0) continue;
      if (a == b) {
        require_input(box.periodic[a], method_ + ": the cell stretches along axis " +
                                           std::to_string(a) + " (L = " + figure(L(a, b)) +
                                           " 1/s), which is not periodic");
      } else {
        require_input(a == 0 && b == 1, method_ + ": velocity gradient entry (" +
                                            std::to_string(a) + ", " + std::to_string(b) +
                                            ") = " + figure(L(a, b)) +
                                            " 1/s; only (0, 1), shear of x along y, is supported");
        require_input(box.periodic[0] && box.periodic[1],
                      method_ + ": shear of the cell (L(0, 1) = " + figure(L(a, b)) +
                          " 1/s) needs periodic x and y (Lees–Edwards)");
      }
    }
  state_.velocity_gradient = L;
}

template <int dim>
bool CellBoundary<dim>::advance(double dt, std::vector<Vec<dim>>& centres) {
  for (auto& wall : state_.walls) wall.point += dt * wall.velocity;
  if (!deforming()) return false;
  // Affine map of the centres and the cell about its middle (the cell's own motion).
  Box<dim>& box = state_.box;
  const Mat<dim> F = dt * state_.velocity_gradient;
  const Vec<dim> mid = middle();
  for (auto& c : centres) c += F * (c - mid);
  const Vec<dim> half = 0.5 * box.extent();
  for (int d = 0; d < dim; ++d) {
    box.min[d] = mid[d] - half[d] * (1 + F(d, d));
    box.max[d] = mid[d] + half[d] * (1 + F(d, d));
  }
  state_.lees_edwards_offset += F(0, 1) * box.extent()[1];
  return true;
}

template <int dim>
std::array<int, dim> CellBoundary<dim>::wrap(Vec<dim>& x) const {
  const Box<dim>& box = state_.box;
  const Vec<dim> length = box.extent();
  std::array<int, dim> moved;
  moved.fill(0);
  constexpr std::array<int, 3> order{1, 0, 2};  // y first: its faces slide x by the offset
  for (int q = 0; q < dim; ++q) {
    const int d = order[q];
    if (!box.periodic[d]) continue;
    const double k = std::floor((x[d] - box.min[d]) / length[d]);
    if (k != 0) {
      x[d] -= k * length[d];
      if (d == 1) x[0] -= k * state_.lees_edwards_offset;
      moved[d] = static_cast<int>(k);
    }
  }
  return moved;
}

template <int dim>
void CellBoundary<dim>::check_clamps(const std::vector<int>& clamp) const {
  const std::size_t walls = state_.walls.size();
  for (std::size_t i = 0; i < clamp.size(); ++i)
    require_input(clamp[i] < static_cast<int>(walls),
                  method_ + " particles: particle " + std::to_string(i) + " is clamped to wall " +
                      std::to_string(clamp[i]) + ", but there are " + std::to_string(walls) +
                      " walls");
}

template <int dim>
void CellBoundary<dim>::hold_clamped(ParticleState<dim>& s) const {
  // Along its wall's normal a clamped particle moves with the wall (its force there is the
  // wall's, take_clamped_loads, so the kicks keep this); it does not rotate.
  for (std::size_t i = 0; i < s.clamp.size(); ++i) {
    const int w = s.clamp[i];
    if (w < 0) continue;
    const PlaneWall<dim>& wall = state_.walls[static_cast<std::size_t>(w)];
    s.velocity[i] += (wall.velocity - s.velocity[i]).dot(wall.normal) * wall.normal;
    s.angular_velocity[i].setZero();
  }
}

template <int dim>
void CellBoundary<dim>::take_clamped_loads(ParticleState<dim>& s, Mat<dim>& moment,
                                           double& force_sum, int& count) {
  for (std::size_t i = 0; i < s.clamp.size(); ++i) {
    const int w = s.clamp[i];
    if (w < 0) continue;
    auto& wall = state_.walls[static_cast<std::size_t>(w)];
    const double along = s.force[i].dot(wall.normal);
    const Vec<dim> held = -along * wall.normal;  // the wall's force on the particle
    s.force[i] += held;
    s.torque[i].setZero();
    wall.force -= held;
    const Vec<dim> lever = -wall.distance(s.position[i]) * wall.normal;
    moment.noalias() += held * lever.transpose();
    force_sum += std::abs(along);
    ++count;
  }
}

template <int dim>
void CellBoundary<dim>::set_state(const CellState<dim>& state) {
  state_.box = state.box;
  state_.walls = state.walls;
  set_velocity_gradient(state.velocity_gradient);
  state_.lees_edwards_offset = state.lees_edwards_offset;
}

template class CellBoundary<2>;
template class CellBoundary<3>;

}  // namespace forcechain::dem
