#include "dem/particle_state.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/errors.h"

namespace forcechain::dem {

template <int dim>
double particle_mass(double density, double radius) {
  return density * ball_volume<dim>(radius);
}

template <int dim>
double particle_inertia(double mass, double radius) {
  return (dim == 2 ? 0.5 : 0.4) * mass * radius * radius;
}

template <int dim>
ParticleState<dim> particles_from_packing(const Packing<dim>& packing,
                                          const MaterialTable& materials, double density) {
  validate_packing(packing, "md particles");
  if (!(std::isfinite(density) && density >= 0)) {
    std::ostringstream out;
    out << "md particles: density = " << density
        << " must be positive (or 0: the materials' densities)";
    throw InputError(out.str());
  }
  const bool labelled = !packing.label.empty();
  require_input(!labelled || packing.label.size() == packing.size(),
                "md particles: the packing has " + std::to_string(packing.label.size()) +
                    " labels for " + std::to_string(packing.size()) + " particles");
  ParticleState<dim> state;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const int m = labelled ? packing.label[i] : 0;
    require_input(m >= 0 && m < materials.materials(),
                  "md particles: particle " + std::to_string(i) + " has material label " +
                      std::to_string(m) + ", but the material table has " +
                      std::to_string(materials.materials()) + " materials");
    const double rho = density > 0 ? density : materials.material(m).density;
    const double r = packing.radius[i];
    const double mass = particle_mass<dim>(rho, r);
    state.add(packing.center[i], r, mass, particle_inertia<dim>(mass, r), m);
  }
  return state;
}

template double particle_mass<2>(double, double);
template double particle_mass<3>(double, double);
template double particle_inertia<2>(double, double);
template double particle_inertia<3>(double, double);
template ParticleState<2> particles_from_packing<2>(const Packing<2>&, const MaterialTable&,
                                                    double);
template ParticleState<3> particles_from_packing<3>(const Packing<3>&, const MaterialTable&,
                                                    double);

}  // namespace forcechain::dem
