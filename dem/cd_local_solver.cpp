#include "dem/cd_local_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <complex>

#include "core/errors.h"
#include "dem/cd_problem.h"

namespace forcechain::dem {

namespace {

/// How far a candidate is from the law: |natural map| (dem/cd_problem.h).
template <int dim>
double law_residual(const Mat<dim>& w, const Vec<dim>& q, double mu, const Vec<dim>& r) {
  return natural_map_residual<dim>(r, w * r + q, mu).norm();
}

/// Of several candidates the one nearest to the law: the last resort where round-off leaves
/// every case a hair outside its conditions (a contact at the edge between two of them).
template <int dim>
struct BestCandidate {
  LocalSolution<dim> best;
  double residual = INFINITY;
  void offer(const Mat<dim>& w, const Vec<dim>& q, double mu, const Vec<dim>& r,
             ContactStatus status) {
    const double e = law_residual<dim>(w, q, mu, r);
    if (e < residual) {
      residual = e;
      best = LocalSolution<dim>{r, status};
    }
  }
};

/// The 3D slide case as a function of the slip angle φ, û_t = t(φ) = (cos φ, sin φ).
/// With d(φ) = (1, −μ cos φ, −μ sin φ), r = r_n d, u_n = 0 gives r_n = −q_n/D(φ),
/// D = n·W d = d0 + d1 cos φ + d2 sin φ, and u_t = A(φ)/D with A = a0 + a1 cos φ + a2 sin φ
/// (2-vectors, a_k = −q_n W_t d_k + D_k q_t). The slide is a root of g(φ) = A × t (u_t ∥ t)
/// with D > 0 (r_n > 0) and A·t ≥ 0 (u_t along +t, against −r_t).
struct SlipAngle {
  Eigen::Vector2d a0, a1, a2;
  double d0, d1, d2, q_n, mu;

  SlipAngle(const Mat<3>& w, const Vec<3>& q, double friction) : q_n(q(0)), mu(friction) {
    const Eigen::Vector2d q_t = q.tail<2>();
    d0 = w(0, 0);
    d1 = -mu * w(0, 1);
    d2 = -mu * w(0, 2);
    a0 = -q_n * w.block<2, 1>(1, 0) + d0 * q_t;
    a1 = -q_n * (-mu * w.block<2, 1>(1, 1)) + d1 * q_t;
    a2 = -q_n * (-mu * w.block<2, 1>(1, 2)) + d2 * q_t;
  }
  double scale() const { return a0.norm() + a1.norm() + a2.norm(); }
  Eigen::Vector2d a(double c, double s) const { return a0 + c * a1 + s * a2; }
  /// g(φ) and g'(φ) = A'(φ) × t + A·t.
  double g(double phi, double& derivative) const {
    const double c = std::cos(phi), s = std::sin(phi);
    const Eigen::Vector2d av = a(c, s), da = -s * a1 + c * a2;
    derivative = (da(0) * s - da(1) * c) + (av(0) * c + av(1) * s);
    return av(0) * s - av(1) * c;
  }
  /// Newton on g from φ; true when it reaches a root that is a valid slide.
  bool newton(double& phi) const {
    const double tolerance = 1e-13 * scale();
    for (int iteration = 0; iteration < 30; ++iteration) {
      double dg = 0;
      const double value = g(phi, dg);
      if (!(std::abs(dg) > 0)) return false;
      const double step = value / dg;
      phi -= step;
      if (std::abs(step) <= 1e-15 * (1 + std::abs(phi))) break;
    }
    double dg = 0;
    return std::abs(g(phi, dg)) <= tolerance && valid(phi);
  }
  bool valid(double phi) const {
    const double c = std::cos(phi), s = std::sin(phi);
    const double d = d0 + d1 * c + d2 * s;
    const Eigen::Vector2d av = a(c, s);
    return d > 0 && av(0) * c + av(1) * s >= -1e-12 * scale();
  }
  Vec<3> reaction(double phi) const {
    const double c = std::cos(phi), s = std::sin(phi);
    const double r_n = -q_n / (d0 + d1 * c + d2 * s);
    return Vec<3>(r_n, -mu * r_n * c, -mu * r_n * s);
  }
  /// Every root of g: g(φ) = A0 + A1 cos φ + B1 sin φ + A2 cos 2φ + B2 sin 2φ, and with
  /// z = e^{iφ}, z² g is a polynomial of degree 4 in z whose roots on the unit circle are
  /// the φ sought; they come from its companion matrix, the others are dropped by Newton's
  /// polishing and the checks. Returns the count written to `phis`.
  int roots(std::array<double, 4>& phis) const {
    using C = std::complex<double>;
    const double A0 = 0.5 * (a2(0) - a1(1)), A1 = -a0(1), B1 = a0(0);
    const double A2 = -0.5 * (a2(0) + a1(1)), B2 = 0.5 * (a1(0) - a2(1));
    const std::array<C, 5> coefficient{C(A2, B2) / 2.0, C(A1, B1) / 2.0, C(A0, 0), C(A1, -B1) / 2.0,
                                       C(A2, -B2) / 2.0};  // z^0 .. z^4
    double largest = 0;
    for (const C& x : coefficient) largest = std::max(largest, std::abs(x));
    int degree = 4;
    while (degree > 0 && std::abs(coefficient[degree]) <= 1e-14 * largest) --degree;
    int lowest = 0;  // roots at z = 0 are not on the circle
    while (lowest < degree && std::abs(coefficient[lowest]) <= 1e-14 * largest) ++lowest;
    const int n = degree - lowest;
    if (n <= 0) return 0;
    Eigen::MatrixXcd companion = Eigen::MatrixXcd::Zero(n, n);
    for (int k = 0; k < n; ++k) {
      if (k + 1 < n) companion(k + 1, k) = 1;
      companion(k, n - 1) = -coefficient[lowest + k] / coefficient[degree];
    }
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eigen(companion, false);
    for (int k = 0; k < n; ++k) phis[k] = std::arg(eigen.eigenvalues()(k));
    return n;
  }
};

}  // namespace

template <int dim>
SingleContactSolver<dim>::SingleContactSolver(const Mat<dim>& w, double mu, SlideMethod method)
    : w_(w), mu_(mu), method_(method) {
  require_input(std::isfinite(mu) && mu >= 0,
                "contact friction coefficient = " + figure(mu) + "; expected a finite mu >= 0");
  if (!w.allFinite() || Eigen::LLT<Mat<dim>>(0.5 * (w + w.transpose())).info() != Eigen::Success)
    throw NumericalError("contact Delassus block is not positive definite: W_nn = " +
                         figure(w(0, 0)) + ", det W = " + figure(w.determinant()));
  inverse_ = w.inverse();
  if constexpr (dim == 3) {
    const double size = w.diagonal().cwiseAbs().maxCoeff();
    Mat<3> off = w;
    off.diagonal().setZero();
    ball_shape_ = method == SlideMethod::ball_closed_form &&
                  off.cwiseAbs().maxCoeff() <= 1e-14 * size &&
                  std::abs(w(1, 1) - w(2, 2)) <= 1e-14 * size;
  }
}

template <int dim>
LocalSolution<dim> SingleContactSolver<dim>::solve(const Vec<dim>& q) const {
  if (q(0) >= 0) return {Vec<dim>::Zero(), ContactStatus::open};
  if (mu_ == 0) {
    // Frictionless: the cone is the ray r_t = 0; u_t is free.
    Vec<dim> r = Vec<dim>::Zero();
    r(0) = -q(0) / w_(0, 0);
    return {r, ContactStatus::slide};
  }
  const Vec<dim> stick = -(inverse_ * q);
  if (stick(0) > 0 && stick.template tail<dim - 1>().norm() <= mu_ * stick(0))
    return {stick, ContactStatus::stick};
  return slide(q, stick);
}

template <int dim>
LocalSolution<dim> SingleContactSolver<dim>::slide(const Vec<dim>& q, const Vec<dim>& stick) const {
  if constexpr (dim == 2) {
    // r = r_n (1, −s μ), s = ±1 the sign of u_t.
    for (const double s : {1.0, -1.0}) {
      const double d = w_(0, 0) - s * mu_ * w_(0, 1);
      if (!(d > 0)) continue;
      const double r_n = -q(0) / d;
      const Vec<2> r(r_n, -s * mu_ * r_n);
      const double u_t = w_(1, 0) * r(0) + w_(1, 1) * r(1) + q(1);
      if (s * u_t >= 0) return {r, ContactStatus::slide};
    }
    BestCandidate<2> best;
    best.offer(w_, q, mu_, project_on_coulomb_cone<2>(stick, mu_), ContactStatus::stick);
    for (const double s : {1.0, -1.0}) {
      const double d = w_(0, 0) - s * mu_ * w_(0, 1);
      if (d > 0)
        best.offer(w_, q, mu_, Vec<2>(-q(0) / d, s * mu_ * q(0) / d), ContactStatus::slide);
    }
    return best.best;
  } else {
    if (ball_shape_) {
      // W = diag(a, b, b): u_t = q_t + b r_t, so û_t = q_t/|q_t| and r_n = −q_n/a.
      const double r_n = -q(0) / w_(0, 0);
      const Eigen::Vector2d q_t = q.template tail<2>();
      const double norm = q_t.norm();
      if (norm > 0) {
        Vec<3> r;
        r(0) = r_n;
        r.template tail<2>() = (-mu_ * r_n / norm) * q_t;
        return {r, ContactStatus::slide};
      }
    }
    const SlipAngle slip(w_, q, mu_);
    // First guess: the slip direction under the frictionless impulse r = (−q_n/W_nn, 0, 0);
    // second: the direction opposite to the stick impulse's tangential part.
    const Eigen::Vector2d frictionless_slip =
        q.template tail<2>() - (q(0) / w_(0, 0)) * w_.template block<2, 1>(1, 0);
    if (method_ != SlideMethod::roots) {
      double phi = std::atan2(frictionless_slip(1), frictionless_slip(0));
      if (slip.newton(phi)) return {slip.reaction(phi), ContactStatus::slide};
      phi = std::atan2(-stick(2), -stick(1));
      if (slip.newton(phi)) return {slip.reaction(phi), ContactStatus::slide};
    }
    BestCandidate<3> best;
    best.offer(w_, q, mu_, project_on_coulomb_cone<3>(stick, mu_), ContactStatus::stick);
    std::array<double, 4> phis{};
    const int count = slip.roots(phis);
    for (int k = 0; k < count; ++k) {
      double root = phis[k];
      if (slip.newton(root)) {
        best.offer(w_, q, mu_, slip.reaction(root), ContactStatus::slide);
      } else if (slip.valid(phis[k])) {
        best.offer(w_, q, mu_, slip.reaction(phis[k]), ContactStatus::slide);
      }
    }
    return best.best;
  }
}

template <int dim>
LocalSolution<dim> solve_single_contact(const Mat<dim>& w, const Vec<dim>& q, double mu,
                                        SlideMethod method) {
  return SingleContactSolver<dim>(w, mu, method).solve(q);
}

template class SingleContactSolver<2>;
template class SingleContactSolver<3>;
template LocalSolution<2> solve_single_contact(const Mat<2>&, const Vec<2>&, double, SlideMethod);
template LocalSolution<3> solve_single_contact(const Mat<3>&, const Vec<3>&, double, SlideMethod);

}  // namespace forcechain::dem
