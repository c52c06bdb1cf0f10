#pragma once
// Particles of soft-contact MD (physics.md §3): their masses and moments of inertia, and
// their state made from a packing. The state itself is plain data (core/md_state.h). Spheres
// in 3D, disks in 2D (mass and moment of inertia per unit thickness, physics.md: plane
// problems of unit thickness).
#include "core/md_state.h"
#include "core/packing.h"
#include "core/vec.h"
#include "dem/contact_geometry.h"
#include "dem/materials.h"

namespace forcechain::dem {

using forcechain::ParticleState;

/// m = ρ π r² (disk, per unit thickness) or ρ 4/3 π r³ (sphere) [kg].
template <int dim>
double particle_mass(double density, double radius);
/// I = m r²/2 (disk) or 2/5 m r² (solid sphere) [kg·m²].
template <int dim>
double particle_inertia(double mass, double radius);

/// Particles at rest at the packing's centres, material = packing label (0 when the packing
/// has no labels). density > 0 sets every particle's density [kg/m³]; density = 0 takes
/// each particle's material density. InputError for a label that is not a material of the
/// table, a negative or non-finite density, or an invalid packing.
template <int dim>
ParticleState<dim> particles_from_packing(const Packing<dim>& packing,
                                          const MaterialTable& materials, double density = 0);

}  // namespace forcechain::dem
