// One contact solved exactly (dem/cd_local_solver.h, physics.md §4): open, stick and slide
// against their closed forms in 2D and 3D (3D also through the general slide, for a block
// whose answer is known), and 10^4 random positive definite blocks and free velocities whose
// solutions satisfy the De Saxcé law to round-off.
#include <gtest/gtest.h>

#include <random>

#include "core/errors.h"
#include "dem/cd_local_solver.h"
#include "dem/cd_problem.h"

using namespace forcechain;
using namespace forcechain::dem;

namespace {

// |natural map| relative to the largest of |r|, |u|, |q|: how far (r, u = W r + q) is from
// Signorini–Coulomb, in the scale of the problem.
template <int dim>
double relative_law_residual(const Mat<dim>& w, const Vec<dim>& q, double mu, const Vec<dim>& r) {
  const Vec<dim> u = w * r + q;
  const double scale = std::max({r.norm(), u.norm(), q.norm()});
  return natural_map_residual<dim>(r, u, mu).norm() / scale;
}

// Round-off of a handful of operations on O(1) numbers.
constexpr double kExact = 1e-14;

TEST(CdLocalSolver, OpenStickSlideInClosedForm2D) {
  const Mat<2> w = Vec<2>(2.0, 6.0).asDiagonal();  // two disks: W_tt = 3 W_nn
  const double mu = 0.5;
  // Open: q_n ≥ 0, r = 0.
  auto s = solve_single_contact<2>(w, Vec<2>(0.3, -5.0), mu);
  EXPECT_EQ(s.status, ContactStatus::open);
  EXPECT_EQ(s.reaction, Vec<2>::Zero());
  // Stick: r = −W⁻¹q = (0.5, 0.1), |r_t| = 0.1 ≤ μ r_n = 0.25.
  s = solve_single_contact<2>(w, Vec<2>(-1.0, -0.6), mu);
  EXPECT_EQ(s.status, ContactStatus::stick);
  EXPECT_LE((s.reaction - Vec<2>(0.5, 0.1)).norm(), kExact);
  // Slide both ways: r_n = −q_n/W_nn = 0.5, r_t = −μ r_n sign(u_t) = ∓0.25, u_t = q_t + 6 r_t.
  for (const double sign : {1.0, -1.0}) {
    s = solve_single_contact<2>(w, Vec<2>(-1.0, sign * 3.0), mu);
    EXPECT_EQ(s.status, ContactStatus::slide) << sign;
    EXPECT_LE((s.reaction - Vec<2>(0.5, -sign * 0.25)).norm(), kExact) << sign;
    EXPECT_GT(sign * (w * s.reaction + Vec<2>(-1.0, sign * 3.0))(1), 0) << sign;
  }
  // Coupled block (an eccentric contact): slide with s = +1 gives r_n = −q_n/(W_nn − μ W_nt).
  const Mat<2> coupled = (Mat<2>() << 2.0, 0.8, 0.8, 6.0).finished();
  const Vec<2> q(-1.0, 4.0);
  s = solve_single_contact<2>(coupled, q, mu);
  const double r_n = 1.0 / (2.0 - 0.5 * 0.8);
  EXPECT_EQ(s.status, ContactStatus::slide);
  EXPECT_LE((s.reaction - Vec<2>(r_n, -0.5 * r_n)).norm(), kExact);
  // Frictionless: r_t = 0, r_n = −q_n/W_nn whatever q_t.
  s = solve_single_contact<2>(coupled, q, 0.0);
  EXPECT_LE((s.reaction - Vec<2>(0.5, 0)).norm(), kExact);
}

// 3D, a ball's block diag(a, b, b): stick r = −W⁻¹ q; slide r_n = −q_n/a, r_t = −μ r_n q̂_t.
// Checked through the closed form, the general slide (Newton on the slip angle, the quartic
// where Newton fails) and the quartic's roots alone, which must all find the same.
TEST(CdLocalSolver, OpenStickSlideInClosedForm3D) {
  const Mat<3> w = Vec<3>(1.0, 3.5, 3.5).asDiagonal();
  const double mu = 0.4;
  for (const SlideMethod method :
       {SlideMethod::ball_closed_form, SlideMethod::general, SlideMethod::roots}) {
    const int m = static_cast<int>(method);
    const SingleContactSolver<3> solver(w, mu, method);
    auto s = solver.solve(Vec<3>(1e-3, 2.0, -1.0));
    EXPECT_EQ(s.status, ContactStatus::open);
    EXPECT_EQ(s.reaction, Vec<3>::Zero());
    // Stick: r = (2, 0.2, −0.1), |r_t| = 0.224 ≤ 0.8.
    s = solver.solve(Vec<3>(-2.0, -0.7, 0.35));
    EXPECT_EQ(s.status, ContactStatus::stick);
    EXPECT_LE((s.reaction - Vec<3>(2.0, 0.2, -0.1)).norm(), kExact);
    // Slide in every direction of the tangent plane, with the cone's apex at r_n = 2.
    for (int k = 0; k < 16; ++k) {
      const double angle = 2 * M_PI * k / 16 + 0.1;
      const Vec<3> q(-2.0, 5 * std::cos(angle), 5 * std::sin(angle));
      s = solver.solve(q);
      const Vec<3> expected(2.0, -0.8 * std::cos(angle), -0.8 * std::sin(angle));
      EXPECT_EQ(s.status, ContactStatus::slide) << m << " " << k;
      EXPECT_LE((s.reaction - expected).norm(), kExact * 10) << m << " " << k;
      EXPECT_LE(relative_law_residual<3>(w, q, mu, s.reaction), kExact) << m << " " << k;
    }
  }
}

// A general block with n–t coupling: the slide found must satisfy u_n = 0, r on the cone's
// surface and u_t along −r_t, each to round-off (there is no closed form to compare with).
TEST(CdLocalSolver, CoupledBlockSlidesOnTheConeSurface3D) {
  Mat<3> a;
  a << 1.0, 0.3, -0.2, 0.1, 0.8, 0.4, -0.3, 0.2, 1.1;
  const Mat<3> w = a * a.transpose() + 0.2 * Mat<3>::Identity();
  const double mu = 0.6;
  const Vec<3> q(-1.0, 2.0, -1.5);
  const auto s = solve_single_contact<3>(w, q, mu);
  ASSERT_EQ(s.status, ContactStatus::slide);
  const Vec<3> u = w * s.reaction + q;
  const double scale = q.norm();
  EXPECT_LE(std::abs(u(0)), kExact * scale);
  EXPECT_NEAR(s.reaction.tail<2>().norm(), mu * s.reaction(0), kExact * s.reaction.norm());
  const Eigen::Vector2d u_t = u.tail<2>(), r_t = s.reaction.tail<2>();
  EXPECT_GT(u_t.norm(), 0.1 * scale);
  EXPECT_NEAR(u_t.normalized().dot(-r_t.normalized()), 1.0, kExact);
}

// 10^4 random problems per dimension: W = A Aᵀ + 0.05·1 (A uniform in [−1, 1]: condition
// numbers up to ~10^3), q uniform in [−1, 1]^dim, μ uniform in [0, 1.5]. Each solution
// satisfies the law to 1e-12 of the problem's scale (round-off of the solve times the
// conditioning of the block). Every case occurs. In 3D also with the slide found from the
// quartic's roots alone (Newton finds nearly every slide first, so the roots would
// otherwise go untested).
template <int dim>
void random_blocks_satisfy_the_law(SlideMethod method = SlideMethod::ball_closed_form) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> entry(-1, 1), friction(0, 1.5);
  int count[3] = {0, 0, 0};
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    Mat<dim> a;
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) a(i, j) = entry(rng);
    const Mat<dim> w = a * a.transpose() + 0.05 * Mat<dim>::Identity();
    Vec<dim> q;
    for (int i = 0; i < dim; ++i) q(i) = entry(rng);
    const double mu = friction(rng);
    const auto s = solve_single_contact<dim>(w, q, mu, method);
    ++count[static_cast<int>(s.status)];
    const double residual = relative_law_residual<dim>(w, q, mu, s.reaction);
    worst = std::max(worst, residual);
    EXPECT_LE(residual, 1e-12) << "problem " << k << ": mu " << mu << "\nW\n"
                               << w << "\nq " << q.transpose();
  }
  EXPECT_GT(count[0], 1000);  // open: q_n ≥ 0, half of them
  EXPECT_GT(count[1], 300);   // stick
  EXPECT_GT(count[2], 300);   // slide
  ::testing::Test::RecordProperty("worst_relative_residual", figure(worst, 3));
}

TEST(CdLocalSolver, RandomBlocksSatisfyTheLaw2D) { random_blocks_satisfy_the_law<2>(); }
TEST(CdLocalSolver, RandomBlocksSatisfyTheLaw3D) { random_blocks_satisfy_the_law<3>(); }
TEST(CdLocalSolver, RandomBlocksSatisfyTheLawByTheQuarticsRoots3D) {
  random_blocks_satisfy_the_law<3>(SlideMethod::roots);
}

TEST(CdLocalSolver, RejectsABlockThatIsNotPositiveDefinite) {
  EXPECT_THROW(SingleContactSolver<3>(Vec<3>(1.0, -1.0, 1.0).asDiagonal(), 0.3), NumericalError);
  EXPECT_THROW(SingleContactSolver<2>(Mat<2>::Identity(), -0.1), InputError);
}

// The cone projection against its three cases: inside (itself), in the polar cone (0), and
// onto the surface, where x − P(x) is normal to the cone's generator through P(x).
TEST(CdLocalSolver, ConeProjectionInClosedForm) {
  const double mu = 0.5;
  EXPECT_EQ(project_on_coulomb_cone<3>(Vec<3>(1, 0.3, 0.3), mu), Vec<3>(1, 0.3, 0.3));
  EXPECT_EQ(project_on_coulomb_cone<3>(Vec<3>(-1, 0.3, 0.3), mu), Vec<3>::Zero());
  const Vec<3> x(1, 3, 4), p = project_on_coulomb_cone<3>(x, mu);
  // (n + μ|t|)/(1 + μ²) = (1 + 2.5)/1.25 = 2.8, tangential μ·2.8 = 1.4 along (3, 4)/5.
  EXPECT_LE((p - Vec<3>(2.8, 0.84, 1.12)).norm(), kExact);
  EXPECT_NEAR((x - p).dot(p), 0.0, kExact);
}

}  // namespace
