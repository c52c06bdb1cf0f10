#pragma once
// Interparticle forces from a solved lattice (physics.md §2, "Contact forces from the
// lattice"), as a ContactNetwork with method "lem".
#include "core/contact_network.h"
#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "core/packing.h"

namespace forcechain::lattice {

/// One contact per pair of particles i < j joined by a cementing bridge (lattice.bridge_pairs,
/// kind cementing_bridge) or, if they have no bridge, by at least one direct contact bond
/// (lattice.bond_is_contact, kind contact).
///
/// The rule. The contact plane S of the pair is normal to the centre line, n = (c_j − c_i)/|c_j −
/// c_i|, through the point p of the centre line midway between the two particle surfaces, p = c_i +
/// ½(R_i + |c_j − c_i| − R_j)·n; p is the contact point. The bonds of the pair are those whose two
/// nodes each lie in particle i, in particle j, or (matrix nodes) in the pair's bridge
/// (lattice.node_bridge); for a bridged pair they include its direct contact bonds. A bond crosses
/// S if one node is on the i side ((x − p)·n < 0) and the other is not. The contact force is the
/// force that the j side exerts on the i side through these bonds, f_ij = Σ (force of the bond on
/// its i-side node), from solution.bond_force (force on node a; the force on node b is its
/// opposite). It is stored with ContactNetwork::add(i, j, p, n, c_j − c_i, f_ij, kind): normal
/// force −f_ij·n (compression positive), tangential the rest. Bond moments are not part of a
/// ContactNetwork and are left out. Periodic images are not considered (centres and nodes are taken
/// as they are).
template <int dim>
ContactNetwork<dim> lattice_contact_forces(const Packing<dim>& packing,
                                           const LatticeGeometry<dim>& lattice,
                                           const LatticeSolution<dim>& solution);

}  // namespace forcechain::lattice
