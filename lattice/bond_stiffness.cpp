#include "lattice/bond_stiffness.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

#include "core/errors.h"

#include "lattice/facet_spring.h"
#include "lattice/frame_beam.h"
#include "lattice/series_bond.h"

namespace forcechain::lattice {

template <int dim>
const PhaseProperties& bond_phase(const LatticeGeometry<dim>& lattice, std::size_t bond,
                                  const LemModel& model) {
  switch (lattice.bond_kind.at(bond)) {
    case BondKind::particle:
      return model.particle;
    case BondKind::matrix:
      return model.matrix;
    case BondKind::interface:
      return model.interface;
  }
  throw std::logic_error("bond_phase: unknown bond kind of bond " + std::to_string(bond));
}

namespace {

constexpr double shear_coefficient = 5.0 / 6.0;  // κ of a rectangular section

double shear_modulus(double youngs_modulus, double poisson_ratio) {
  return youngs_modulus / (2 * (1 + poisson_ratio));
}

// The pieces of an interface bond in series (LemModel::InterfaceBonds::series).
template <int dim>
std::vector<BondPiece> series_pieces(const LatticeGeometry<dim>& lattice, std::size_t bond,
                                     const LemModel& model, int& crossings) {
  if (lattice.bond_particle_length.size() != lattice.bonds())
    throw InputError(
        "lem: \"Interface bonds\" = series needs each bond's length inside the particles "
        "(/lattice/bond_particle_length), which this lattice lacks: build it with the lattice "
        "stage over a packing");
  const auto [ia, ib] = lattice.bond_nodes[bond];
  const std::array<bool, 2> in_particle = {
      lattice.node_phase[std::size_t(ia)] == NodePhase::particle,
      lattice.node_phase[std::size_t(ib)] == NodePhase::particle};
  const double L =
      (lattice.node_position[std::size_t(ib)] - lattice.node_position[std::size_t(ia)]).norm();
  return bond_pieces(L, in_particle, lattice.bond_particle_length[bond], model, crossings);
}

// 3D: the facet's second-moment tensor, which the facet springs and the beams of the facet's
// own section need.
const Mat<3>& facet_second_moment(const LatticeGeometry<3>& lattice, std::size_t bond) {
  if (lattice.bond_facet_second_moment.size() != lattice.bonds())
    throw InputError(
        "lem: this 3D lattice lacks its facets' second-moment tensors "
        "(bond_facet_second_moment holds " +
        std::to_string(lattice.bond_facet_second_moment.size()) + " for " +
        std::to_string(lattice.bonds()) +
        " bonds), which facet springs and beams of the facet's own section (Beam "
        "height ratio = 0) need: build the lattice with the lattice stage, or give "
        "beams a Beam height ratio > 0");
  return lattice.bond_facet_second_moment[bond];
}

template <int dim>
FacetSpring<dim> facet_spring(const LatticeGeometry<dim>& lattice, std::size_t bond,
                              double youngs_modulus, double shear_ratio) {
  if constexpr (dim == 2) {
    const double t = lattice.thickness;
    return {lattice.bond_facet_center.at(bond), lattice.bond_area.at(bond) / t, t, youngs_modulus,
            shear_ratio};
  } else {
    return {lattice.bond_facet_center.at(bond), lattice.bond_area.at(bond),
            facet_second_moment(lattice, bond), youngs_modulus, shear_ratio};
  }
}

// A beam bond's section (bond_stiffness.h): A, I (3D: I_z) and, in 3D, I_y, J and the axis y.
struct BeamGeometry {
  double area;
  double inertia;
  BeamSectionAxes axes;
  double height = 0;  // 2D: h, A = h·t
};

// Saint-Venant torsion constant of a square of side h: 0.1406 h^4 (Roark's Formulas for Stress
// and Strain, table 10.7).
constexpr double square_torsion_factor = 0.1406;

template <int dim>
BeamGeometry beam_geometry(const LatticeGeometry<dim>& lattice, std::size_t bond, double L,
                           const LemModel& model) {
  if constexpr (dim == 2) {
    const double t = lattice.thickness;
    const double h =
        model.beam_height_ratio > 0 ? model.beam_height_ratio * L : lattice.bond_area.at(bond) / t;
    return {h * t, t * h * h * h / 12, {}, h};
  } else {
    if (model.beam_height_ratio > 0) {
      const double h = model.beam_height_ratio * L, h4 = h * h * h * h;
      return {h * h, h4 / 12, {h4 / 12, square_torsion_factor * h4, Vec<3>::Zero()}};
    }
    // The facet's own section: its principal second moments, the first principal direction
    // (that of the smaller one, I_z = ∫y² dA) as the axis y. The normal n is lifted above
    // both in-plane values (by 2J) so that it is the eigen-solver's last vector.
    const auto [ia, ib] = lattice.bond_nodes[bond];
    const Vec<3> n =
        (lattice.node_position[std::size_t(ib)] - lattice.node_position[std::size_t(ia)]) / L;
    const Mat<3> P = Mat<3>::Identity() - n * n.transpose();
    const Mat<3> S = P * facet_second_moment(lattice, bond) * P;
    const Eigen::SelfAdjointEigenSolver<Mat<3>> eigen(S + 2 * S.trace() * n * n.transpose());
    const double I_z = eigen.eigenvalues()[0], I_y = eigen.eigenvalues()[1];
    return {lattice.bond_area.at(bond), I_z, {I_y, I_y + I_z, eigen.eigenvectors().col(0)}};
  }
}

}  // namespace

template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model) {
  const PhaseProperties& phase = bond_phase(lattice, bond, model);
  const auto [ia, ib] = lattice.bond_nodes.at(bond);
  const Vec<dim>& a = lattice.node_position[ia];
  const Vec<dim>& b = lattice.node_position[ib];
  const double L = (b - a).norm();
  const bool series = model.interface_bonds == InterfaceBonds::series &&
                      lattice.bond_kind[bond] == BondKind::interface;
  int crossings = 0;
  const std::vector<BondPiece> pieces =
      series ? series_pieces(lattice, bond, model, crossings) : std::vector<BondPiece>{};

  if (model.element == BondElement::facet_spring) {
    const double E = series ? series_youngs_modulus(pieces, crossings, model.interface_stiffness)
                            : phase.youngs_modulus;
    return facet_spring_stiffness<dim>(a, b, facet_spring(lattice, bond, E, model.shear_ratio));
  }
  const BeamGeometry beam = beam_geometry(lattice, bond, L, model);
  const bool timoshenko = model.element == BondElement::timoshenko_beam;
  if (series) {
    std::vector<BeamSegment> segments;
    for (const BondPiece& p : pieces) {
      const double G = shear_modulus(p.youngs_modulus, p.poisson_ratio);
      segments.push_back({p.length, p.youngs_modulus, timoshenko ? G : 0.0, G});
    }
    std::vector<BeamJoint> joints;
    if (model.interface_stiffness > 0) {
      // The adherence layer: k_i per unit area normally, k_i/(2(1+ν)) tangentially.
      // k_i·A (2D evaluated as k_i·h·t).
      const double axial = dim == 2 ? model.interface_stiffness * beam.height * lattice.thickness
                                    : model.interface_stiffness * beam.area;
      joints.assign(std::size_t(crossings),
                    {axial, shear_modulus(axial, model.interface.poisson_ratio)});
    }
    return piecewise_frame_beam_stiffness<dim>(a, b, beam.area, beam.inertia, shear_coefficient,
                                               segments, joints, beam.axes);
  }
  const double E = phase.youngs_modulus, G = shear_modulus(E, phase.poisson_ratio);
  BeamSection section{E, beam.area, beam.inertia, 0};
  if (timoshenko)
    section.shear_parameter = timoshenko_shear_parameter(section, L, G, shear_coefficient);
  if constexpr (dim == 3) {
    section.inertia_y = beam.axes.inertia_y;
    section.torsion_constant = beam.axes.torsion_constant;
    section.torsion_shear_modulus = G;
    section.principal_axis = beam.axes.principal_axis;
    if (timoshenko)
      section.shear_parameter_z =
          timoshenko_shear_parameter({E, beam.area, beam.axes.inertia_y}, L, G, shear_coefficient);
  }
  return frame_beam_stiffness<dim>(a, b, section);
}

template const PhaseProperties& bond_phase<2>(const LatticeGeometry<2>&, std::size_t,
                                              const LemModel&);
template const PhaseProperties& bond_phase<3>(const LatticeGeometry<3>&, std::size_t,
                                              const LemModel&);
template BondMatrix<2> bond_stiffness<2>(const LatticeGeometry<2>&, std::size_t, const LemModel&);
template BondMatrix<3> bond_stiffness<3>(const LatticeGeometry<3>&, std::size_t, const LemModel&);

}  // namespace forcechain::lattice
