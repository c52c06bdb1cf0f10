#include "dem/cohesive_bond.h"

#include <cmath>

#include "dem/law_checks.h"
#include "dem/tangential_spring.h"

namespace forcechain::dem {

CohesiveBond::CohesiveBond(const BondStiffness& stiffness, const BondStrength& strength)
    : stiffness_(stiffness), strength_(strength) {
  detail::check_positive("CohesiveBond", "normal stiffness", stiffness.normal);
  detail::check_non_negative("CohesiveBond", "tangential stiffness", stiffness.tangential);
  detail::check_non_negative("CohesiveBond", "bending stiffness", stiffness.bending);
  detail::check_non_negative("CohesiveBond", "twisting stiffness", stiffness.twisting);
  detail::check_threshold("CohesiveBond", "tensile strength", strength.tensile);
  detail::check_threshold("CohesiveBond", "shear strength", strength.shear);
  detail::check_threshold("CohesiveBond", "bending strength", strength.bending);
}

template <int dim>
BondState<dim> CohesiveBond::form(const ContactGeometry<dim>& g) {
  BondState<dim> state;
  state.rest_overlap = g.overlap;
  state.normal = g.normal;
  return state;
}

template <int dim>
BondForce<dim> CohesiveBond::force(const ContactGeometry<dim>& g, BondState<dim>& state) const {
  BondForce<dim> out;
  if (state.broken) return out;
  double spin = 0;
  if constexpr (dim == 3) spin = g.mean_angular_velocity.dot(g.normal) * g.dt;

  state.shear_force =
      rotate_into_tangent_plane<dim>(state.shear_force, state.normal, g.normal, spin);
  state.shear_force -= stiffness_.tangential * g.dt * g.tangential_velocity();
  AngularVec<dim> wb = g.relative_angular_velocity;
  if constexpr (dim == 3) {
    const double wn = wb.dot(g.normal);
    wb -= wn * g.normal;
    state.bending_moment =
        rotate_into_tangent_plane<3>(state.bending_moment, state.normal, g.normal, spin);
    state.twisting_moment -= stiffness_.twisting * g.dt * wn;
  }
  state.bending_moment -= stiffness_.bending * g.dt * wb;
  state.normal = g.normal;

  const double fn = stiffness_.normal * (g.overlap - state.rest_overlap);
  if (-fn > strength_.tensile || state.shear_force.norm() > strength_.shear ||
      state.bending_moment.norm() > strength_.bending) {
    state.broken = true;
    out.broke = true;
    return out;
  }
  out.normal_force = fn;
  out.tangential_force = state.shear_force;
  out.moment = state.bending_moment;
  if constexpr (dim == 3) out.moment += state.twisting_moment * g.normal;
  return out;
}

#define FORCECHAIN_INSTANTIATE(dim)                                                              \
  template BondState<dim> CohesiveBond::form<dim>(const ContactGeometry<dim>&);                  \
  template BondForce<dim> CohesiveBond::force<dim>(const ContactGeometry<dim>&, BondState<dim>&) \
      const;
FORCECHAIN_INSTANTIATE(2)
FORCECHAIN_INSTANTIATE(3)
#undef FORCECHAIN_INSTANTIATE

}  // namespace forcechain::dem
