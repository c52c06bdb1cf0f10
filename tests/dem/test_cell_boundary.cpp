// The cell and boundary of a sample on its own (dem/cell_boundary): the affine map of the
// centres and the extents under a velocity gradient, the Lees–Edwards offset and the wrap
// across the sheared faces, the walls' translation, the clamps of platen particles (velocity
// along the wall's normal, the load the wall takes), against closed forms; bad gradients and
// clamps are InputErrors naming the entry.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "dem/cell_boundary.h"
#include "dem/walls.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

template <int dim>
Box<dim> periodic_box(const Vec<dim>& max) {
  Box<dim> box;
  box.min.setZero();
  box.max = max;
  box.periodic.fill(true);
  return box;
}

/// The periodic cell [0, 1] × [0, 2] sheared at γ̇ = L_xy = rate.
CellBoundary<2> sheared_cell(double rate) {
  CellBoundary<2> cell(periodic_box<2>(Vec<2>(1, 2)), {});
  Mat<2> L = Mat<2>::Zero();
  L(0, 1) = rate;
  cell.set_velocity_gradient(L);
  return cell;
}

/// The bottom and top walls of the unit cube (inward normals ±e_z), at rest.
std::vector<PlaneWall<3>> platens() {
  return {make_wall<3>("bottom", Vec<3>::Zero(), Vec<3>::UnitZ()),
          make_wall<3>("top", Vec<3>(0, 0, 1), -Vec<3>::UnitZ())};
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return "";
}

// Round-off: each step's map is a few operations on numbers of order 1 (ε ≈ 2.2e-16), and the
// series below run at most 100 steps: 1e-13 absolute on lengths of order 1 leaves a factor of
// about five above the worst accumulation, and is ten orders below a wrong factor dt or L.
constexpr double kRoundOff = 1e-13;

}  // namespace

// c ← c + dt L (c − c_mid) for a diagonal L: each axis stretches about the cell's middle,
// which stays put, and the extents follow L_d ← L_d (1 + dt L_dd); after n steps the extents
// are L_d (1 + dt L_dd)^n and a centre's distance to the middle scales by the same factor.
TEST(CellBoundary, AffineMapOfCentresAndExtents3d) {
  CellBoundary<3> cell(periodic_box<3>(Vec<3>(2, 1, 3)), {});
  Mat<3> L = Mat<3>::Zero();
  L.diagonal() = Vec<3>(-0.1, 0.2, 0.05);
  cell.set_velocity_gradient(L);
  EXPECT_TRUE(cell.deforming());
  const Vec<3> middle(1, 0.5, 1.5);
  std::vector<Vec<3>> centres{Vec<3>(0.3, 0.9, 2.7), Vec<3>(1.9, 0.1, 0.2), middle};
  const std::vector<Vec<3>> start = centres;
  const double dt = 0.01;
  const int steps = 100;
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(cell.advance(dt, centres));
  for (int d = 0; d < 3; ++d) {
    const double factor = std::pow(1 + dt * L(d, d), steps);
    const double extent = Vec<3>(2, 1, 3)[d] * factor;
    EXPECT_NEAR(cell.box().min[d], middle[d] - extent / 2, kRoundOff) << "axis " << d;
    EXPECT_NEAR(cell.box().max[d], middle[d] + extent / 2, kRoundOff) << "axis " << d;
    for (std::size_t i = 0; i < centres.size(); ++i)
      EXPECT_NEAR(centres[i][d], middle[d] + factor * (start[i][d] - middle[d]), kRoundOff)
          << "centre " << i << ", axis " << d;
  }
  EXPECT_EQ(cell.lees_edwards_offset(), 0);  // no shear, no offset
}

// Simple shear γ̇ = L_xy: x ← x + dt γ̇ (y − y_mid), y unchanged, the extents unchanged, and the
// offset of the top images grows by dt γ̇ L_y per step: Δ = n dt γ̇ L_y.
TEST(CellBoundary, LeesEdwardsOffsetAndShearedCentres2d) {
  const double rate = 0.5, dt = 0.02;
  CellBoundary<2> cell = sheared_cell(rate);
  std::vector<Vec<2>> centres{Vec<2>(0.4, 1.8), Vec<2>(0.6, 0.2)};
  const std::vector<Vec<2>> start = centres;
  const int steps = 40;
  for (int k = 0; k < steps; ++k) cell.advance(dt, centres);
  EXPECT_NEAR(cell.lees_edwards_offset(), steps * dt * rate * 2, kRoundOff);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    EXPECT_NEAR(centres[i][0], start[i][0] + steps * dt * rate * (start[i][1] - 1), kRoundOff);
    EXPECT_EQ(centres[i][1], start[i][1]);
  }
  EXPECT_EQ(cell.box().extent(), Vec<2>(1, 2));
}

// Crossing the top face of a sheared cell enters at the bottom slid back by the offset Δ, then
// x wraps: (x, L_y + h) → (x − Δ − k L_x, h) with k the cells crossed along x.
TEST(CellBoundary, WrapAcrossTheShearedFaces2d) {
  CellBoundary<2> cell = sheared_cell(1);
  std::vector<Vec<2>> none;
  cell.advance(0.15, none);  // Δ = 0.15 · 1 · 2 = 0.3
  ASSERT_NEAR(cell.lees_edwards_offset(), 0.3, 1e-15);
  Vec<2> above(0.2, 2.25);  // one cell up: x − 0.3 = −0.1, then one cell left along x
  const auto moved = cell.wrap(above);
  EXPECT_EQ(moved[1], 1);
  EXPECT_EQ(moved[0], -1);
  EXPECT_NEAR(above[0], 0.9, 1e-15);
  EXPECT_NEAR(above[1], 0.25, 1e-15);
  Vec<2> inside(0.5, 1.0);
  const auto stays = cell.wrap(inside);
  EXPECT_EQ(stays[0], 0);
  EXPECT_EQ(stays[1], 0);
  EXPECT_EQ(inside, Vec<2>(0.5, 1.0));
}

// Walls translate by dt v each step (no rotation); without a velocity gradient the centres
// are left alone and advance says no map was made.
TEST(CellBoundary, WallsMoveWithTheirVelocities3d) {
  Box<3> box;
  box.min.setZero();
  box.max.setOnes();
  std::vector<PlaneWall<3>> walls = platens();
  walls[0].velocity = Vec<3>(0, 0, 0.2);
  walls[1].velocity = Vec<3>(0.1, 0, -0.3);
  CellBoundary<3> cell(box, walls);
  std::vector<Vec<3>> centres{Vec<3>(0.5, 0.5, 0.5)};
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(cell.advance(0.05, centres));
  EXPECT_EQ(centres[0], Vec<3>(0.5, 0.5, 0.5));
  EXPECT_NEAR((cell.walls()[0].point - Vec<3>(0, 0, 0.1)).norm(), 0, kRoundOff);
  EXPECT_NEAR((cell.walls()[1].point - Vec<3>(0.05, 0, 0.85)).norm(), 0, kRoundOff);
  EXPECT_EQ(cell.walls()[1].normal, -Vec<3>::UnitZ());
}

// A platen particle clamped to the top wall (n = −e_z, moving down at 0.5): hold_clamped
// gives it the wall's normal velocity and no spin, its tangential velocity kept; the wall
// takes the normal part of its force (F = (3, 4, 5): the particle keeps (3, 4, 0), the wall's
// resultant gets (0, 0, 5)) and the torque; the stress moment gets the wall's force on it,
// (0, 0, −5), times the lever from its centre to the plane, (0, 0, 0.02): M_zz = −0.1.
TEST(CellBoundary, ClampedParticlesMoveAndLoadTheirWall3d) {
  Box<3> box;
  box.min.setZero();
  box.max.setOnes();
  std::vector<PlaneWall<3>> walls = platens();
  walls[1].velocity = Vec<3>(0, 0, -0.5);
  CellBoundary<3> cell(box, walls);
  ParticleState<3> s;
  s.add(Vec<3>(0.5, 0.5, 0.98), 0.05, 1, 1);
  s.add(Vec<3>(0.5, 0.5, 0.5), 0.05, 1, 1);
  s.clamp = {1, -1};
  for (std::size_t i = 0; i < 2; ++i) {
    s.velocity[i] = Vec<3>(1, 2, 3);
    s.angular_velocity[i] = Vec<3>(4, 5, 6);
    s.force[i] = Vec<3>(3, 4, 5);
    s.torque[i] = Vec<3>(7, 8, 9);
  }
  cell.hold_clamped(s);
  EXPECT_EQ(s.velocity[0], Vec<3>(1, 2, -0.5));
  EXPECT_EQ(s.angular_velocity[0], Vec<3>::Zero());
  EXPECT_EQ(s.velocity[1], Vec<3>(1, 2, 3));  // free
  EXPECT_EQ(s.angular_velocity[1], Vec<3>(4, 5, 6));

  Mat<3> moment = Mat<3>::Zero();
  double force_sum = 0;
  int count = 0;
  cell.take_clamped_loads(s, moment, force_sum, count);
  EXPECT_EQ(s.force[0], Vec<3>(3, 4, 0));
  EXPECT_EQ(s.torque[0], Vec<3>::Zero());
  EXPECT_EQ(s.force[1], Vec<3>(3, 4, 5));
  EXPECT_EQ(s.torque[1], Vec<3>(7, 8, 9));
  EXPECT_EQ(cell.walls()[1].force, Vec<3>(0, 0, 5));
  EXPECT_EQ(cell.walls()[0].force, Vec<3>::Zero());
  Mat<3> expected = Mat<3>::Zero();
  expected(2, 2) = -5 * 0.02;
  EXPECT_NEAR((moment - expected).norm(), 0, 1e-15);
  EXPECT_EQ(force_sum, 5);
  EXPECT_EQ(count, 1);
}

TEST(CellBoundary, BadGradientsAndClampsAreInputErrors) {
  Box<2> box;
  box.min.setZero();
  box.max.setOnes();
  box.periodic = {true, false};
  CellBoundary<2> cell(box, {make_wall<2>("bottom", Vec<2>::Zero(), Vec<2>::UnitY())}, "cd");
  Mat<2> stretch_y = Mat<2>::Zero();
  stretch_y(1, 1) = -0.1;
  std::string message = input_error_of([&] { cell.set_velocity_gradient(stretch_y); });
  EXPECT_NE(message.find("cd: the cell stretches along axis 1"), std::string::npos) << message;
  Mat<2> shear_yx = Mat<2>::Zero();
  shear_yx(1, 0) = 0.1;
  message = input_error_of([&] { cell.set_velocity_gradient(shear_yx); });
  EXPECT_NE(message.find("entry (1, 0)"), std::string::npos) << message;
  Mat<2> shear_xy = Mat<2>::Zero();
  shear_xy(0, 1) = 0.1;
  message = input_error_of([&] { cell.set_velocity_gradient(shear_xy); });
  EXPECT_NE(message.find("needs periodic x and y"), std::string::npos) << message;
  EXPECT_TRUE(cell.velocity_gradient().isZero(0));  // unchanged by the refused ones
  message = input_error_of([&] { cell.check_clamps({-1, 0, 1}); });
  EXPECT_NE(message.find("particle 2 is clamped to wall 1, but there are 1 walls"),
            std::string::npos)
      << message;
}

// The state of a checkpoint comes back whole, and a gradient that the box does not allow is
// refused there too.
TEST(CellBoundary, StateRoundTrips2d) {
  CellBoundary<2> cell = sheared_cell(0.3);
  std::vector<Vec<2>> none;
  cell.advance(0.1, none);
  CellBoundary<2> copy;
  copy.set_state(cell.state());
  EXPECT_EQ(copy.velocity_gradient(), cell.velocity_gradient());
  EXPECT_EQ(copy.velocity_gradient()(0, 1), 0.3);
  EXPECT_EQ(copy.lees_edwards_offset(), cell.lees_edwards_offset());
  EXPECT_EQ(copy.box().min, cell.box().min);
  EXPECT_EQ(copy.box().max, cell.box().max);
  CellState<2> walled = cell.state();
  walled.box.periodic = {true, false};
  EXPECT_THROW(copy.set_state(walled), InputError);
}
