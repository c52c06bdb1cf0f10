#include "lattice/frame_beam.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace forcechain::lattice {

double timoshenko_shear_parameter(const BeamSection& section, double length, double shear_modulus,
                                  double shear_coefficient) {
  return 12 * section.youngs_modulus * section.inertia /
         (shear_coefficient * shear_modulus * section.area * length * length);
}

namespace {

// The local-frame stiffness (x along a→b) turned into the global frame: u_local = T u_global
// node by node, T = [cos sin 0; −sin cos 0; 0 0 1].
BondMatrix<2> to_global_frame(const BondMatrix<2>& local, const Vec<2>& d) {
  const double L = d.norm(), cs = d.x() / L, sn = d.y() / L;
  BondMatrix<2> T = BondMatrix<2>::Zero();
  for (int n = 0; n < 2; ++n) T.block<3, 3>(3 * n, 3 * n) << cs, sn, 0, -sn, cs, 0, 0, 0, 1;
  return T.transpose() * local * T;
}

// 3D: the direction cosines R (rows x, y, z of the local frame, BeamSection) act on u and θ of
// both nodes alike.
BondMatrix<3> to_global_frame(const BondMatrix<3>& local, const Mat<3>& R) {
  BondMatrix<3> Q = BondMatrix<3>::Zero();
  for (int block = 0; block < 4; ++block) Q.block<3, 3>(3 * block, 3 * block) = R;
  return Q.transpose() * local * Q;
}

// Rows x = n, y ⟂ n along the section's principal axis, z = x × y. A zero axis takes the
// coordinate axis least aligned with n, made orthogonal to it (deterministic, so that a lattice
// is assembled the same every time).
Mat<3> local_axes(const Vec<3>& n, const Vec<3>& principal_axis, const char* who) {
  Vec<3> y = principal_axis;
  if (y.squaredNorm() == 0) {
    int least = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(n[i]) < std::abs(n[least])) least = i;
    y = Vec<3>::Unit(least);
  } else if (!(std::abs(y.dot(n)) <= 1e-6 * y.norm())) {
    throw std::invalid_argument(std::string(who) +
                                ": the section's principal axis is not perpendicular to the bond");
  }
  y = (y - y.dot(n) * n).normalized();
  Mat<3> R;
  R.row(0) = n.transpose();
  R.row(1) = y.transpose();
  R.row(2) = n.cross(y).transpose();
  return R;
}

// Bending stiffness (Przemieniecki 1968 ch. 5) on (v_a, θ_a, v_b, θ_b) of the plane whose
// rotation is `rotation_sign`·dv/dx: +1 for the x–y plane (θ_z), −1 for x–z (θ_y = −dw/dx).
template <int n_dofs>
void add_bending(Eigen::Matrix<double, n_dofs, n_dofs>& k, const int (&dofs)[4], double EI,
                 double L, double phi, double rotation_sign) {
  const double c = EI / (L * L * L * (1 + phi));
  const double kb[4][4] = {{12, 6 * L, -12, 6 * L},
                           {6 * L, (4 + phi) * L * L, -6 * L, (2 - phi) * L * L},
                           {-12, -6 * L, 12, -6 * L},
                           {6 * L, (2 - phi) * L * L, -6 * L, (4 + phi) * L * L}};
  const double sign[4] = {1, rotation_sign, 1, rotation_sign};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) k(dofs[i], dofs[j]) = sign[i] * sign[j] * (c * kb[i][j]);
}

// An axial (or torsional) bar k·[1 −1; −1 1] on DOFs i (node a) and j (node b).
template <int n_dofs>
void add_bar(Eigen::Matrix<double, n_dofs, n_dofs>& k, int i, int j, double stiffness) {
  k(i, i) = k(j, j) = stiffness;
  k(i, j) = k(j, i) = -stiffness;
}

// Flexibility at b, in one bending plane and axially, of the piecewise cantilever clamped at a
// (frame_beam.h).
struct CantileverFlexibility {
  double axial = 0;               // f_u
  double vv = 0, vt = 0, tt = 0;  // [v; θ] = [vv vt; vt tt] [V; M]
};

CantileverFlexibility cantilever_flexibility(double L, double area, double inertia,
                                             double shear_coefficient,
                                             const std::vector<BeamSegment>& segments,
                                             const std::vector<BeamJoint>& joints) {
  CantileverFlexibility f;
  double x0 = 0;
  for (const BeamSegment& s : segments) {
    if (!(s.length >= 0 && s.youngs_modulus > 0 && s.shear_modulus >= 0))
      throw std::invalid_argument("piecewise_frame_beam_stiffness: invalid segment");
    const double x1 = x0 + s.length, EI = s.youngs_modulus * inertia;
    const double r0 = L - x0, r1 = L - x1;  // lever arms of the tip load at the ends
    f.axial += s.length / (s.youngs_modulus * area);
    f.tt += s.length / EI;
    f.vt += (r0 * r0 - r1 * r1) / (2 * EI);
    f.vv += (r0 * r0 * r0 - r1 * r1 * r1) / (3 * EI);
    if (s.shear_modulus > 0) f.vv += s.length / (shear_coefficient * s.shear_modulus * area);
    x0 = x1;
  }
  if (std::abs(x0 - L) > 1e-9 * L)
    throw std::invalid_argument("piecewise_frame_beam_stiffness: the segments are not the bond");
  for (const BeamJoint& j : joints) {
    if (!(j.axial_stiffness > 0 && j.shear_stiffness > 0))
      throw std::invalid_argument("piecewise_frame_beam_stiffness: invalid joint");
    f.axial += 1 / j.axial_stiffness;
    f.vv += 1 / j.shear_stiffness;
  }
  return f;
}

}  // namespace

template <int dim>
BondMatrix<dim> frame_beam_stiffness(const Vec<dim>& a, const Vec<dim>& b,
                                     const BeamSection& section) {
  const Vec<dim> d = b - a;
  const double L = d.norm();
  if (!(L > 0)) throw std::invalid_argument("frame_beam_stiffness: zero-length bond");
  const double E = section.youngs_modulus;
  const double ka = E * section.area / L;
  BondMatrix<dim> k = BondMatrix<dim>::Zero();  // local frame
  if constexpr (dim == 2) {
    add_bar(k, 0, 3, ka);
    add_bending(k, {1, 2, 4, 5}, E * section.inertia, L, section.shear_parameter, 1);
    return to_global_frame(k, d);
  } else {
    if (!(section.inertia_y > 0 && section.torsion_constant > 0 &&
          section.torsion_shear_modulus > 0))
      throw std::invalid_argument(
          "frame_beam_stiffness: a 3D beam needs I_y, a torsion constant and a shear modulus");
    add_bar(k, 0, 6, ka);
    add_bar(k, 3, 9, section.torsion_shear_modulus * section.torsion_constant / L);
    add_bending(k, {1, 5, 7, 11}, E * section.inertia, L, section.shear_parameter, 1);
    add_bending(k, {2, 4, 8, 10}, E * section.inertia_y, L, section.shear_parameter_z, -1);
    return to_global_frame(k, local_axes(d / L, section.principal_axis, "frame_beam_stiffness"));
  }
}

template <int dim>
BondMatrix<dim> piecewise_frame_beam_stiffness(const Vec<dim>& a, const Vec<dim>& b, double area,
                                               double inertia, double shear_coefficient,
                                               const std::vector<BeamSegment>& segments,
                                               const std::vector<BeamJoint>& joints,
                                               const BeamSectionAxes& axes) {
  const Vec<dim> d = b - a;
  const double L = d.norm();
  if (!(L > 0)) throw std::invalid_argument("piecewise_frame_beam_stiffness: zero-length bond");
  // Flexibility at b of the cantilever clamped at a: axial f_u; bending over (V, M).
  const CantileverFlexibility f =
      cantilever_flexibility(L, area, inertia, shear_coefficient, segments, joints);
  if constexpr (dim == 2) {
    Eigen::Matrix3d flexibility;
    flexibility << f.axial, 0, 0, 0, f.vv, f.vt, 0, f.vt, f.tt;
    const Eigen::Matrix3d tip = flexibility.inverse();
    Eigen::Matrix<double, 3, 6> transfer;
    transfer << -1, 0, 0, 1, 0, 0,  //
        0, -1, -L, 0, 1, 0,         //
        0, 0, -1, 0, 0, 1;
    return to_global_frame(transfer.transpose() * tip * transfer, d);
  } else {
    if (!(axes.inertia_y > 0 && axes.torsion_constant > 0))
      throw std::invalid_argument(
          "piecewise_frame_beam_stiffness: a 3D beam needs I_y and a torsion constant");
    const CantileverFlexibility fz =
        cantilever_flexibility(L, area, axes.inertia_y, shear_coefficient, segments, joints);
    double twist = 0;  // Σ ℓ/(G J)
    for (const BeamSegment& s : segments) {
      if (!(s.torsion_shear_modulus > 0))
        throw std::invalid_argument(
            "piecewise_frame_beam_stiffness: a 3D beam needs each segment's torsion shear "
            "modulus");
      twist += s.length / (s.torsion_shear_modulus * axes.torsion_constant);
    }
    // Tip stiffness on d = (u, v, w, θ_x, θ_y, θ_z): each plane's 2 × 2 flexibility inverted.
    Eigen::Matrix<double, 6, 6> tip = Eigen::Matrix<double, 6, 6>::Zero();
    tip(0, 0) = 1 / f.axial;
    tip(3, 3) = 1 / twist;
    const auto invert_plane = [&](const CantileverFlexibility& p, int v, int t, double sign) {
      Eigen::Matrix2d flexibility;
      flexibility << p.vv, sign * p.vt, sign * p.vt, p.tt;
      const Eigen::Matrix2d k = flexibility.inverse();
      tip(v, v) = k(0, 0);
      tip(v, t) = tip(t, v) = k(0, 1);
      tip(t, t) = k(1, 1);
    };
    invert_plane(f, 1, 5, 1);    // x–y: (v, θ_z) with I_z
    invert_plane(fz, 2, 4, -1);  // x–z: (w, θ_y) with I_y, θ_y = −dw/dx
    Eigen::Matrix<double, 6, 12> transfer = Eigen::Matrix<double, 6, 12>::Zero();
    transfer.leftCols<6>() = -Eigen::Matrix<double, 6, 6>::Identity();
    transfer.rightCols<6>() = Eigen::Matrix<double, 6, 6>::Identity();
    transfer(1, 5) = -L;  // v_b − v_a − θz_a L
    transfer(2, 4) = L;   // w_b − w_a + θy_a L
    return to_global_frame(
        BondMatrix<3>(transfer.transpose() * tip * transfer),
        local_axes(d / L, axes.principal_axis, "piecewise_frame_beam_stiffness"));
  }
}

template BondMatrix<2> frame_beam_stiffness<2>(const Vec<2>&, const Vec<2>&, const BeamSection&);
template BondMatrix<3> frame_beam_stiffness<3>(const Vec<3>&, const Vec<3>&, const BeamSection&);
template BondMatrix<2> piecewise_frame_beam_stiffness<2>(const Vec<2>&, const Vec<2>&, double,
                                                         double, double,
                                                         const std::vector<BeamSegment>&,
                                                         const std::vector<BeamJoint>&,
                                                         const BeamSectionAxes&);
template BondMatrix<3> piecewise_frame_beam_stiffness<3>(const Vec<3>&, const Vec<3>&, double,
                                                         double, double,
                                                         const std::vector<BeamSegment>&,
                                                         const std::vector<BeamJoint>&,
                                                         const BeamSectionAxes&);

}  // namespace forcechain::lattice
