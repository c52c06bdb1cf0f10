// Particle stresses against closed forms, and the volume-weighted sum against the boundary
// stress of hand-built equilibrium networks (physics.md §6).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "analysis/particle_stress.h"
#include "core/errors.h"

using namespace forcechain;
using namespace forcechain::analysis;

namespace {

constexpr double pi = 3.14159265358979323846;

// Contact (i, j) with normal n (i → j), contact point on i's surface, f_n compressive.
template <int dim>
void press(ContactNetwork<dim>& net, const Packing<dim>& pk, int i, int j, const Vec<dim>& point,
           const Vec<dim>& n, double fn, const Vec<dim>& ft = Vec<dim>::Zero()) {
  net.pairs.push_back({i, j});
  net.point.push_back(point);
  net.normal.push_back(n);
  net.branch.push_back(pk.center[j] - pk.center[i]);
  net.normal_force.push_back(fn);
  net.tangential_force.push_back(ft);
  net.kind.push_back(ContactKind::contact);
}

template <int dim>
double free_volume(double r, double nu) {
  return dim == 2 ? pi * 4 * r * r / (4 * nu) : pi * 8 * r * r * r / (6 * nu);
}

// Diametral compression: particle 0 (radius R) between platens 1 (above) and 2 (below),
// force F at each pole along y. Closed form (tension-positive): σ_yy = −2FR/V, rest 0.
template <int dim>
void diametral(double thickness) {
  const double R = 0.5, F = 3.0, nu = 0.8;
  Packing<dim> pk;
  pk.box.min = Vec<dim>::Constant(-5);
  pk.box.max = Vec<dim>::Constant(5);
  Vec<dim> c = Vec<dim>::Zero();
  c[0] = 0.3;
  c[1] = 0.7;
  const Vec<dim> y = Vec<dim>::Unit(1);
  pk.add(c, R);
  pk.add(c + 2 * R * y, R);
  pk.add(c - 2 * R * y, R);
  ContactNetwork<dim> net;
  press(net, pk, 0, 1, Vec<dim>(c + R * y), y, F);
  press(net, pk, 2, 0, Vec<dim>(c - R * y), y, F);  // listed from the platen's side
  ParticleStressOptions opt;
  opt.solid_fraction = nu;
  opt.thickness = thickness;
  const auto s = particle_stresses(pk, net, opt);
  const double V = free_volume<dim>(R, nu) * (dim == 2 ? thickness : 1.0);
  EXPECT_NEAR(s.free_volume[0], V, 1e-14 * V);
  Mat<dim> expected = Mat<dim>::Zero();
  expected(1, 1) = -2 * F * R / V;
  EXPECT_LT((s.stress[0] - expected).norm(), 1e-12 * expected.norm()) << s.stress[0];
  EXPECT_NEAR(s.pressure[0], 2 * F * R / (dim * V), 1e-12 * F * R / V);
  EXPECT_DOUBLE_EQ(s.mean_stress[0], -s.pressure[0]);
  EXPECT_EQ(s.contacts[0], 2);
  // Each platen is pushed away by its one contact: σ = −F R y⊗y / V as well, per pole.
  expected(1, 1) = -F * R / V;
  EXPECT_LT((s.stress[1] - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((s.stress[2] - expected).norm(), 1e-12 * expected.norm());
}

// N equal radial forces F on particle 0 from neighbours 1..N: σ = −p I, p = N F R/(dim V).
template <int dim>
void isotropic(const std::vector<Vec<dim>>& directions) {
  const double R = 0.25, F = 2.0, nu = 0.6;
  Packing<dim> pk;
  pk.box.min = Vec<dim>::Constant(-2);
  pk.box.max = Vec<dim>::Constant(2);
  pk.add(Vec<dim>::Zero(), R);
  ContactNetwork<dim> net;
  for (const Vec<dim>& n : directions) {
    pk.add(2 * R * n, R);
    press(net, pk, 0, int(pk.size()) - 1, Vec<dim>(R * n), n, F);
  }
  ParticleStressOptions opt;
  opt.solid_fraction = nu;
  const auto s = particle_stresses(pk, net, opt);
  const double V = free_volume<dim>(R, nu);
  const double p = directions.size() * F * R / (dim * V);
  EXPECT_LT((s.stress[0] + p * Mat<dim>::Identity()).norm(), 1e-12 * p) << s.stress[0];
  EXPECT_NEAR(s.pressure[0], p, 1e-12 * p);
}

}  // namespace

TEST(ParticleStress, DiametralCompressionOfADiskMatchesClosedForm) { diametral<2>(1.0); }
TEST(ParticleStress, DiametralCompressionOfADiskWithThickness) { diametral<2>(0.01); }
TEST(ParticleStress, DiametralCompressionOfASphereMatchesClosedForm) { diametral<3>(1.0); }

TEST(ParticleStress, EqualRadialForcesGiveIsotropicPressure2D) {
  for (int N : {3, 4, 6, 7}) {
    std::vector<Vec<2>> dirs;
    for (int k = 0; k < N; ++k)
      dirs.emplace_back(std::cos(2 * pi * k / N + 0.3), std::sin(2 * pi * k / N + 0.3));
    isotropic<2>(dirs);
  }
}

TEST(ParticleStress, EqualRadialForcesGiveIsotropicPressure3D) {
  // ±x, ±y, ±z rotated by an arbitrary rotation: Σ n⊗n = 2I stays isotropic.
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec<3>> dirs;
  for (int d = 0; d < 3; ++d)
    for (double s : {1.0, -1.0}) dirs.push_back(Q * (s * Vec<3>::Unit(d)));
  isotropic<3>(dirs);
}

namespace {

// Three disks (radius R) stacked as a pyramid in a box [0, 4R] × [0, (2+√3)R]: the top disk is
// pushed down by the top wall with P, the lower ones rest on the bottom wall and are held by
// the side walls. Equilibrium by hand: the top–lower contacts carry N = P/√3 along ±60°, the
// bottom wall P/2 on each lower disk, the side walls P/(2√3). The walls are particles 3..6
// (bottom, top, left, right) that are left out of the sum. The configuration is rotated by Q
// (the box with it), thickness t: forces are totals, volume = area × t.
struct Pyramid {
  Packing<2> packing;
  ContactNetwork<2> network;
  Mat<2> boundary_stress;  // independent: −(wall force)/(wall length·t) on each face, rotated
  double volume;
};

Pyramid pyramid(double angle, double thickness) {
  const double R = 0.1, P = 5.0, H = (2 + std::sqrt(3.0)) * R, W = 4 * R;
  const Eigen::Matrix2d Q = Eigen::Rotation2Dd(angle).toRotationMatrix();
  Pyramid py;
  auto at = [&](double x, double y) { return Vec<2>(Q * Vec<2>(x, y)); };
  py.packing.box.min = Vec<2>(-10, -10);  // not used: the volume is passed
  py.packing.box.max = Vec<2>(10, 10);
  py.packing.add(at(R, R), R);                           // 0 lower left
  py.packing.add(at(3 * R, R), R);                       // 1 lower right
  py.packing.add(at(2 * R, R + std::sqrt(3.0) * R), R);  // 2 top
  py.packing.add(at(2 * R, -R), R);                      // 3 bottom wall
  py.packing.add(at(2 * R, H + R), R);                   // 4 top wall
  py.packing.add(at(-R, H / 2), R);                      // 5 left wall
  py.packing.add(at(W + R, H / 2), R);                   // 6 right wall
  const double N = P / std::sqrt(3.0);
  auto dir = [&](double x, double y) { return Vec<2>(Q * Vec<2>(x, y).normalized()); };
  const Vec<2> up = dir(0, 1), right = dir(1, 0);
  auto& pk = py.packing;
  auto& net = py.network;
  press(net, pk, 0, 2, at(1.5 * R, R + std::sqrt(3.0) / 2 * R), dir(1, std::sqrt(3.0)), N);
  press(net, pk, 2, 1, at(2.5 * R, R + std::sqrt(3.0) / 2 * R), dir(1, -std::sqrt(3.0)), N);
  press(net, pk, 3, 0, at(R, 0), up, P / 2);
  press(net, pk, 1, 3, at(3 * R, 0), Vec<2>(-up), P / 2);
  press(net, pk, 2, 4, at(2 * R, H), up, P);
  press(net, pk, 5, 0, at(0, R), right, P / (2 * std::sqrt(3.0)));
  press(net, pk, 1, 6, at(W, R), right, P / (2 * std::sqrt(3.0)));
  Mat<2> local = Mat<2>::Zero();
  local(0, 0) = -(P / (2 * std::sqrt(3.0))) / (H * thickness);  // side walls: force/height
  local(1, 1) = -P / (W * thickness);                           // top wall: force/width
  py.boundary_stress = Q * local * Q.transpose();
  py.volume = W * H * thickness;
  return py;
}

}  // namespace

TEST(ParticleStress, VolumeWeightedSumEqualsBoundaryStressOfAnEquilibriumPyramid) {
  for (double angle : {0.0, 0.4, -1.1})
    for (double t : {1.0, 0.02}) {
      const Pyramid py = pyramid(angle, t);
      ParticleStressOptions opt;
      opt.solid_fraction = 3 * pi * 0.01 / (0.4 * (2 + std::sqrt(3.0)) * 0.1);  // the 3 disks
      opt.thickness = t;
      const auto s = particle_stresses(py.packing, py.network, opt);
      std::vector<bool> grains(7, false);
      grains[0] = grains[1] = grains[2] = true;
      const auto cmp =
          compare_with_macroscopic_stress(py.packing, s, py.boundary_stress, grains, py.volume);
      EXPECT_LT(cmp.relative_difference, 1e-12) << "angle " << angle << " t " << t << "\n"
                                                << cmp.volume_weighted;
      // Σ V_i over the three disks is the box volume when ν is theirs.
      EXPECT_NEAR(s.free_volume[0] + s.free_volume[1] + s.free_volume[2], py.volume,
                  1e-12 * py.volume);
      // Each disk is in equilibrium, so its σ_i is symmetric.
      for (int p = 0; p < 3; ++p)
        EXPECT_LT((s.stress[p] - s.stress[p].transpose()).norm(), 1e-10 * s.stress[p].norm());
    }
}

TEST(ParticleStress, VolumeWeightedSumEqualsBoundaryStressOfATriaxialCubicStack) {
  // 2×2×2 spheres (radius R) in a box [0, 4R]^3, walls as particles 8..13 (−x, +x, −y, ...).
  // Every contact along axis d carries F_d: each sphere is in equilibrium, each wall of axis
  // d carries 4 F_d over an area (4R)², so σ_dd = −4 F_d/(16 R²) (tension-positive).
  const double R = 0.2;
  const Vec<3> F(1.0, 2.5, 4.0);
  Packing<3> pk;
  pk.box.min = Vec<3>::Zero();
  pk.box.max = Vec<3>::Constant(4 * R);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) pk.add(Vec<3>(R + 2 * R * a, R + 2 * R * b, R + 2 * R * c), R);
  for (int d = 0; d < 3; ++d)
    for (double side : {0.0, 1.0}) {
      Vec<3> w = Vec<3>::Constant(2 * R);
      w[d] = side > 0 ? 5 * R : -R;
      pk.add(w, R);
    }
  ContactNetwork<3> net;
  for (int p = 0; p < 8; ++p)
    for (int d = 0; d < 3; ++d) {
      const Vec<3> e = Vec<3>::Unit(d);
      const Vec<3>& c = pk.center[p];
      const bool low = c[d] < 2 * R;
      const int wall = 8 + 2 * d + (low ? 0 : 1);
      press(net, pk, p, wall, Vec<3>(c + (low ? -R : R) * e), Vec<3>(low ? -e : e), F[d]);
      if (low) {  // the neighbour across the middle plane
        int q = -1;
        for (int k = 0; k < 8; ++k)
          if ((pk.center[k] - (c + 2 * R * e)).norm() < 1e-12) q = k;
        press(net, pk, p, q, Vec<3>(c + R * e), e, F[d]);
      }
    }
  const Mat<3> boundary = (-4 * F / (16 * R * R)).asDiagonal();
  ParticleStressOptions opt;
  opt.solid_fraction = 8 * 4.0 / 3 * pi * R * R * R / std::pow(4 * R, 3);
  const auto s = particle_stresses(pk, net, opt);
  std::vector<bool> grains(14, false);
  for (int p = 0; p < 8; ++p) grains[p] = true;
  const auto cmp = compare_with_macroscopic_stress(pk, s, boundary, grains);  // box volume
  EXPECT_LT(cmp.relative_difference, 1e-12) << cmp.volume_weighted;
  EXPECT_NEAR(cmp.volume, std::pow(4 * R, 3), 1e-15);
  // With identical particles in the same state, every σ_i equals the boundary stress.
  for (int p = 0; p < 8; ++p) EXPECT_LT((s.stress[p] - boundary).norm(), 1e-12 * boundary.norm());
}

TEST(ParticleStress, PeriodicTriangularLatticeUnderIsotropicContactForces) {
  // nx × ny periodic triangular lattice of disks (radius R) filling its box exactly, every
  // contact with the same compressive force F. A horizontal cut crosses two inclined contacts
  // per 2R of length, each with vertical component F√3/2: traction √3F/(2R), and by symmetry
  // σ = −(√3/2)(F/R) I. With the box's own solid fraction every particle has this stress, and
  // the contacts across the periodic faces (contact points wrapped into the box) count right.
  const int nx = 6, ny = 4;
  const double R = 0.05, F = 7.0;
  Packing<2> pk;
  pk.box.min = Vec<2>(0, 0);
  pk.box.max = Vec<2>(nx * 2 * R, ny * std::sqrt(3.0) * R);
  pk.box.periodic = {true, true};
  auto id = [&](int a, int b) { return ((b + ny) % ny) * nx + (a + nx) % nx; };
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a)
      pk.add(Vec<2>(R + 2 * R * a + (b % 2) * R, R + std::sqrt(3.0) * R * b), R);
  const Vec<2> L = pk.box.extent();
  ContactNetwork<2> net;
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      const int i = id(a, b), shift = b % 2;
      for (int j : {id(a + 1, b), id(a - 1 + shift, b + 1), id(a + shift, b + 1)}) {
        Vec<2> branch = pk.center[j] - pk.center[i];
        for (int d = 0; d < 2; ++d) branch[d] -= L[d] * std::round(branch[d] / L[d]);
        const Vec<2> n = branch.normalized();
        Vec<2> point = pk.center[i] + R * n;
        for (int d = 0; d < 2; ++d)
          point[d] -= L[d] * std::floor(point[d] / L[d]);  // wrapped into the box
        net.pairs.push_back({i, j});
        net.point.push_back(point);
        net.normal.push_back(n);
        net.branch.push_back(branch);
        net.normal_force.push_back(F);
        net.tangential_force.push_back(Vec<2>::Zero());
        net.kind.push_back(ContactKind::contact);
      }
    }
  const Mat<2> expected = -(std::sqrt(3.0) / 2) * (F / R) * Mat<2>::Identity();
  const auto s = particle_stresses(pk, net);  // ν from the packing: π/(2√3)
  EXPECT_NEAR(s.solid_fraction, pi / (2 * std::sqrt(3.0)), 1e-12);
  for (std::size_t p = 0; p < pk.size(); ++p) {
    EXPECT_LT((s.stress[p] - expected).norm(), 1e-10 * expected.norm()) << p << "\n" << s.stress[p];
    EXPECT_EQ(s.contacts[p], 6);
  }
  EXPECT_LT(compare_with_macroscopic_stress(pk, s, expected).relative_difference, 1e-10);
}

TEST(ParticleStress, LoveFormulaHoldsForArbitraryForcesWhenAllParticlesCount) {
  // Σ_i V_i σ_i = Σ_c f^c ⊗ l^c is an identity (r_i − r_j = branch), equilibrium or not:
  // arbitrary normal and tangential forces in 3D.
  Packing<3> pk;
  pk.box.max = Vec<3>(2, 3, 4);
  std::srand(7);
  auto u = [] { return std::rand() / double(RAND_MAX); };
  for (int p = 0; p < 10; ++p) pk.add(Vec<3>(2 * u(), 3 * u(), 4 * u()), 0.1 + 0.1 * u());
  ContactNetwork<3> net;
  Mat<3> love = Mat<3>::Zero();
  for (int c = 0; c < 25; ++c) {
    const int i = c % 10, j = (c * 3 + 1 + c / 10) % 10;
    if (i == j) continue;
    const Vec<3> l = pk.center[j] - pk.center[i];
    const Vec<3> n = l.normalized();
    Vec<3> t = n.cross(Vec<3>(u(), u(), u())).normalized() * (u() - 0.5);
    const double fn = u() - 0.3;
    press(net, pk, i, j, Vec<3>(pk.center[i] + u() * l), n, fn, t);
    love += (-fn * n + t) * l.transpose();
  }
  const auto s = particle_stresses(pk, net, {0.5, 1.0});
  const Mat<3> sum = volume_weighted_stress(pk, s);
  love /= pk.box.volume();
  EXPECT_LT((sum - love).norm(), 1e-12 * love.norm());
}

TEST(ParticleStress, BadInputIsReported) {
  Packing<2> pk;
  pk.add(Vec<2>(0.5, 0.5), 0.1);
  ContactNetwork<2> net;
  net.pairs.push_back({0, 1});
  net.point.push_back(Vec<2>::Zero());
  net.normal.push_back(Vec<2>::UnitX());
  net.branch.push_back(Vec<2>::UnitX());
  net.normal_force.push_back(1);
  net.tangential_force.push_back(Vec<2>::Zero());
  net.kind.push_back(ContactKind::contact);
  EXPECT_THROW(particle_stresses(pk, net), InputError);  // particle 1 does not exist
  EXPECT_THROW(particle_stresses(pk, ContactNetwork<2>{}, {1.5, 1.0}), InputError);
  EXPECT_THROW(particle_stresses(pk, ContactNetwork<2>{}, {0.5, 0.0}), InputError);
  const auto s = particle_stresses(pk, ContactNetwork<2>{});
  EXPECT_EQ(s.stress[0].norm(), 0.0);
  EXPECT_EQ(compare_with_macroscopic_stress(pk, s, Mat<2>(Mat<2>::Zero())).relative_difference,
            0.0);
}
