#include "lattice/bond_stiffness.h"

#include <stdexcept>

#include "lattice/facet_spring.h"
#include "lattice/frame_beam.h"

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

template <int dim>
BondMatrix<dim> bond_stiffness(const LatticeGeometry<dim>& lattice, std::size_t bond,
                               const LemModel& model) {
  const PhaseProperties& phase = bond_phase(lattice, bond, model);
  const auto [ia, ib] = lattice.bond_nodes.at(bond);
  const Vec<dim>& a = lattice.node_position[ia];
  const Vec<dim>& b = lattice.node_position[ib];
  const double L = (b - a).norm();
  const double t = model.thickness;
  const double facet_length = lattice.bond_area.at(bond) / lattice.thickness;

  if (model.element == BondElement::facet_spring) {
    const FacetSpring<dim> facet{lattice.bond_facet_center.at(bond), facet_length, t,
                                 phase.youngs_modulus, model.shear_ratio};
    return facet_spring_stiffness<dim>(a, b, facet);
  }
  const double h = model.beam_height_ratio > 0 ? model.beam_height_ratio * L : facet_length;
  BeamSection section{phase.youngs_modulus, h * t, t * h * h * h / 12, 0};
  if (model.element == BondElement::timoshenko_beam) {
    const double G = phase.youngs_modulus / (2 * (1 + phase.poisson_ratio));
    section.shear_parameter = timoshenko_shear_parameter(section, L, G, 5.0 / 6.0);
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
