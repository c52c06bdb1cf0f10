#include "lattice/bond_stiffness.h"

#include <stdexcept>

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

}  // namespace

template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model) {
  const PhaseProperties& phase = bond_phase(lattice, bond, model);
  const auto [ia, ib] = lattice.bond_nodes.at(bond);
  const Vec<dim>& a = lattice.node_position[ia];
  const Vec<dim>& b = lattice.node_position[ib];
  const double L = (b - a).norm();
  const double t = lattice.thickness;
  const double facet_length = lattice.bond_area.at(bond) / t;
  const bool series = model.interface_bonds == InterfaceBonds::series &&
                      lattice.bond_kind[bond] == BondKind::interface;
  int crossings = 0;
  const std::vector<BondPiece> pieces =
      series ? series_pieces(lattice, bond, model, crossings) : std::vector<BondPiece>{};

  if (model.element == BondElement::facet_spring) {
    const double E = series ? series_youngs_modulus(pieces, crossings, model.interface_stiffness)
                            : phase.youngs_modulus;
    const FacetSpring<dim> facet{lattice.bond_facet_center.at(bond), facet_length, t, E,
                                 model.shear_ratio};
    return facet_spring_stiffness<dim>(a, b, facet);
  }
  const double h = model.beam_height_ratio > 0 ? model.beam_height_ratio * L : facet_length;
  const bool timoshenko = model.element == BondElement::timoshenko_beam;
  if (series) {
    std::vector<BeamSegment> segments;
    for (const BondPiece& p : pieces)
      segments.push_back({p.length, p.youngs_modulus,
                          timoshenko ? shear_modulus(p.youngs_modulus, p.poisson_ratio) : 0.0});
    std::vector<BeamJoint> joints;
    if (model.interface_stiffness > 0) {
      // The adherence layer: k_i per unit area normally, k_i/(2(1+ν)) tangentially.
      const double axial = model.interface_stiffness * h * t;
      joints.assign(std::size_t(crossings),
                    {axial, shear_modulus(axial, model.interface.poisson_ratio)});
    }
    return piecewise_frame_beam_stiffness<dim>(a, b, h * t, t * h * h * h / 12, shear_coefficient,
                                               segments, joints);
  }
  BeamSection section{phase.youngs_modulus, h * t, t * h * h * h / 12, 0};
  if (timoshenko)
    section.shear_parameter = timoshenko_shear_parameter(
        section, L, shear_modulus(phase.youngs_modulus, phase.poisson_ratio), shear_coefficient);
  return frame_beam_stiffness<dim>(a, b, section);
}

template const PhaseProperties& bond_phase<2>(const LatticeGeometry<2>&, std::size_t,
                                              const LemModel&);
template const PhaseProperties& bond_phase<3>(const LatticeGeometry<3>&, std::size_t,
                                              const LemModel&);
template BondMatrix<2> bond_stiffness<2>(const LatticeGeometry<2>&, std::size_t, const LemModel&);
template BondMatrix<3> bond_stiffness<3>(const LatticeGeometry<3>&, std::size_t, const LemModel&);

}  // namespace forcechain::lattice
