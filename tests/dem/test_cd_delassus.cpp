// The Delassus operator of disks and spheres (dem/cd_delassus.h, physics.md §4): against a
// dense H M⁻¹ Hᵀ whose H is probed from the contacts' kinematics one velocity at a time,
// symmetric, the blocks of an isolated contact in closed form, frames, bad input; 2D and 3D.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/errors.h"
#include "dem/cd_delassus.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

template <int dim>
Vec<dim> random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Vec<dim> v;
  for (int d = 0; d < dim; ++d) v(d) = normal(rng);
  return v.normalized();
}

// A random cluster: 12 particles (two held fixed), 40 contacts between random pairs and with
// walls, levers in general position (not along n: an eccentric contact point), so that every
// term of the operator is exercised.
template <int dim>
struct RandomCluster {
  std::vector<CdContact<dim>> contacts;
  std::vector<BodyMobility> bodies;
  explicit RandomCluster(unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform(0.5, 2.0);
    std::uniform_int_distribution<int> pick(0, 11);
    for (int b = 0; b < 12; ++b)
      bodies.push_back(b == 3 || b == 7 ? fixed_body()
                                        : ball_mobility<dim>(uniform(rng), 0.1 * uniform(rng)));
    for (int c = 0; c < 40; ++c) {
      CdContact<dim> k;
      do {
        k.i = pick(rng);
        k.j = c % 5 == 0 ? kObstacle : pick(rng);
      } while (k.j == k.i || (k.j == kObstacle && !bodies[k.i].moves()) ||
               (k.j != kObstacle && !bodies[k.i].moves() && !bodies[k.j].moves()));
      k.frame = contact_frame<dim>(random_unit<dim>(rng));
      k.lever_i = 0.1 * random_unit<dim>(rng);
      k.lever_j = 0.1 * random_unit<dim>(rng);
      contacts.push_back(k);
    }
  }
};

// H probed column by column: the contacts' relative velocities for each unit velocity and
// unit angular velocity of each particle (relative_velocities, i.e. the kinematics u_c =
// F_c (v_j + ω_j × l_j − v_i − ω_i × l_i), not the operator's assembly).
template <int dim>
Eigen::MatrixXd probed_h(const RandomCluster<dim>& s) {
  constexpr int a = angular_dim<dim>;
  const int nb = static_cast<int>(s.bodies.size()), nc = static_cast<int>(s.contacts.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(dim * nc, (dim + a) * nb);
  for (int b = 0; b < nb; ++b)
    for (int k = 0; k < dim + a; ++k) {
      std::vector<Vec<dim>> v(nb, Vec<dim>::Zero());
      std::vector<AngularVec<dim>> w(nb, AngularVec<dim>::Zero());
      if (k < dim)
        v[b](k) = 1;
      else
        w[b](k - dim) = 1;
      const auto u = relative_velocities<dim>(s.contacts, v, w);
      for (int c = 0; c < nc; ++c) h.block<dim, 1>(dim * c, (dim + a) * b + k) = u[c];
    }
  return h;
}

template <int dim>
void matches_dense_product() {
  constexpr int a = angular_dim<dim>;
  const RandomCluster<dim> s(7);
  const Eigen::MatrixXd h = probed_h(s);
  Eigen::VectorXd inverse_mass((dim + a) * s.bodies.size());
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    inverse_mass.segment<dim>((dim + a) * b).setConstant(s.bodies[b].inverse_mass);
    inverse_mass.segment<a>((dim + a) * b + dim).setConstant(s.bodies[b].inverse_inertia);
  }
  const Eigen::MatrixXd reference = h * inverse_mass.asDiagonal() * h.transpose();
  const Eigen::MatrixXd w = dense(delassus_operator<dim>(s.contacts, s.bodies));
  // Round-off of a few products of O(1) numbers (masses 0.5–2, levers 0.1, inertia ~1e-3).
  EXPECT_LE((w - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff());
  // W is symmetric by construction (H M⁻¹ Hᵀ), to round-off.
  EXPECT_LE((w - w.transpose()).cwiseAbs().maxCoeff(), 1e-13 * w.cwiseAbs().maxCoeff());
  // Blocks only where two contacts share a moving particle: zero blocks are not stored.
  const auto sparse = delassus_operator<dim>(s.contacts, s.bodies);
  for (int c = 0; c < sparse.contacts(); ++c)
    for (std::size_t k = sparse.row_begin(c); k < sparse.row_end(c); ++k) {
      const auto& x = s.contacts[c];
      const auto& y = s.contacts[sparse.column(k)];
      const auto shares = [&](int b) {
        return b != kObstacle && s.bodies[b].moves() && (b == y.i || b == y.j);
      };
      EXPECT_TRUE(shares(x.i) || shares(x.j)) << c << " " << sparse.column(k);
    }
  // add_contact_impulses is Hᵀ: the particles' impulses of random contact impulses.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<Vec<dim>> r(s.contacts.size());
  Eigen::VectorXd flat(dim * s.contacts.size());
  for (std::size_t c = 0; c < r.size(); ++c) {
    for (int d = 0; d < dim; ++d) r[c](d) = uniform(rng);
    flat.segment<dim>(dim * c) = r[c];
  }
  std::vector<Vec<dim>> p(s.bodies.size(), Vec<dim>::Zero());
  std::vector<AngularVec<dim>> l(s.bodies.size(), AngularVec<dim>::Zero());
  add_contact_impulses<dim>(s.contacts, r, p, l);
  const Eigen::VectorXd expected = h.transpose() * flat;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    EXPECT_LE((p[b] - expected.segment<dim>((dim + a) * b)).norm(), 1e-13) << b;
    EXPECT_LE((l[b] - expected.segment<a>((dim + a) * b + dim)).norm(), 1e-13) << b;
  }
}

TEST(CdDelassus, MatchesDenseProductOfProbedKinematics2D) { matches_dense_product<2>(); }
TEST(CdDelassus, MatchesDenseProductOfProbedKinematics3D) { matches_dense_product<3>(); }

// Two balls in contact along n, levers R_i n and −R_j n: W_nn = 1/m_i + 1/m_j; the tangential
// diagonal adds R²/I of each, 2/m for a disk (I = m R²/2), 5/(2m) for a sphere (I = 2/5 m R²),
// i.e. W_tt = 3 (1/m_i + 1/m_j) for disks and 7/2 (1/m_i + 1/m_j) for spheres; no coupling
// between n and t. Against a wall (or a fixed particle) the j terms vanish.
template <int dim>
void isolated_contact_in_closed_form() {
  const double mi = 2.0, mj = 0.5, ri = 0.3, rj = 0.1;
  const Vec<dim> n = Vec<dim>::Ones().normalized();
  const Vec<dim> ci = Vec<dim>::Zero(), cj = (ri + rj) * n, point = ri * n;
  const double spin = dim == 2 ? 2.0 : 2.5;
  for (int other : {0, 1, 2}) {  // 0: a moving particle, 1: a wall, 2: a fixed particle
    const std::vector<BodyMobility> bodies{ball_mobility<dim>(mi, ri),
                                           other == 2 ? fixed_body() : ball_mobility<dim>(mj, rj)};
    const CdContact<dim> c = other == 1 ? obstacle_contact<dim>(0, point, n, ci)
                                        : particle_contact<dim>(0, 1, point, n, ci, cj);
    const DelassusMatrix<dim> w = delassus_operator<dim>({c}, bodies);
    const double inverse_mass = 1 / mi + (other == 0 ? 1 / mj : 0);
    Mat<dim> expected = Mat<dim>::Identity() * (1 + spin) * inverse_mass;
    expected(0, 0) = inverse_mass;
    EXPECT_LE((w.diagonal(0) - expected).cwiseAbs().maxCoeff(), 1e-14 * expected.norm()) << other;
    EXPECT_EQ(w.off_diagonal_blocks(), 0u);
  }
}

TEST(CdDelassus, IsolatedContactBlocksInClosedForm2D) { isolated_contact_in_closed_form<2>(); }
TEST(CdDelassus, IsolatedContactBlocksInClosedForm3D) { isolated_contact_in_closed_form<3>(); }

// Two contacts on one sphere, at its top and bottom (levers l_t = R e_z, l_b = −R e_z): the
// sphere's part of W_bt is F_b (1/m + (1/I) S(l_b)ᵀ S(l_t)) F_tᵀ with S(l)ᵀ S(l') = −[l]×[l']×
// = R² (e_z e_zᵀ − 1) here: a tangential impulse at the top spins the sphere so that the
// bottom point moves against it, 1/m − R²/I = 1/m − 5/(2m) = −3/(2m) tangentially, 1/m along z.
TEST(CdDelassus, TwoContactsOnOneSphereInClosedForm) {
  const double m = 3.0, r = 0.2;
  const Vec<3> c0 = Vec<3>::Zero();
  const std::vector<BodyMobility> bodies{ball_mobility<3>(m, r)};
  const CdContact<3> top = obstacle_contact<3>(0, r * Vec<3>::UnitZ(), Vec<3>::UnitZ(), c0);
  const CdContact<3> bottom = obstacle_contact<3>(0, -r * Vec<3>::UnitZ(), -Vec<3>::UnitZ(), c0);
  const DelassusMatrix<3> w = delassus_operator<3>({top, bottom}, bodies);
  ASSERT_EQ(w.off_diagonal_blocks(), 2u);
  const Mat<3> g = Vec<3>(-1.5 / m, -1.5 / m, 1 / m).asDiagonal();
  const Mat<3> expected = bottom.frame * g * top.frame.transpose();
  EXPECT_LE((w.block(w.row_begin(1)) - expected).cwiseAbs().maxCoeff(), 1e-14 * expected.norm());
  EXPECT_LE((w.block(w.row_begin(0)) - expected.transpose()).cwiseAbs().maxCoeff(),
            1e-14 * expected.norm());
}

template <int dim>
void frames_are_orthonormal_and_right_handed() {
  std::mt19937_64 rng(11);
  std::vector<Vec<dim>> normals;
  for (int k = 0; k < 1000; ++k) normals.push_back(random_unit<dim>(rng));
  for (int d = 0; d < dim; ++d) {
    normals.push_back(Vec<dim>::Unit(d));
    normals.push_back(-Vec<dim>::Unit(d));
  }
  if constexpr (dim == 3) normals.push_back(Vec<3>(1e-9, 0, -1).normalized());
  for (const Vec<dim>& n : normals) {
    const Mat<dim> f = contact_frame<dim>(n);
    EXPECT_LE((f * f.transpose() - Mat<dim>::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((f.row(0).transpose() - n).norm(), 0.0);
    EXPECT_NEAR(f.determinant(), 1.0, 1e-14);  // right-handed: t1 × t2 = n in 3D
  }
}

TEST(CdDelassus, FramesAreOrthonormalAndRightHanded2D) {
  frames_are_orthonormal_and_right_handed<2>();
}
TEST(CdDelassus, FramesAreOrthonormalAndRightHanded3D) {
  frames_are_orthonormal_and_right_handed<3>();
}

TEST(CdDelassus, BadInputNamesTheContact) {
  const Vec<3> z = Vec<3>::Zero(), n = Vec<3>::UnitZ();
  const std::vector<BodyMobility> bodies{fixed_body(), ball_mobility<3>(1, 1)};
  // A fixed particle against a wall: neither side moves.
  EXPECT_THROW(delassus_operator<3>({obstacle_contact<3>(0, z, n, z)}, bodies), InputError);
  // A particle index out of range.
  EXPECT_THROW(delassus_operator<3>({particle_contact<3>(1, 5, z, n, z, z)}, bodies), InputError);
  // A frame that is not orthonormal.
  CdContact<3> skew = obstacle_contact<3>(1, z, n, z);
  skew.frame(1, 1) = 2;
  EXPECT_THROW(delassus_operator<3>({skew}, bodies), InputError);
  EXPECT_THROW(ball_mobility<3>(-1, 1), InputError);
  EXPECT_THROW(ball_mobility<2>(1, 0), InputError);
}

}  // namespace
