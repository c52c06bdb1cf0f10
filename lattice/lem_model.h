#pragma once
// The LEM's constitutive choices and loads (physics.md §2), as read from a scene.
#include <string>
#include <utility>
#include <vector>

namespace forcechain::lattice {

enum class BondElement { euler_bernoulli_beam, timoshenko_beam, facet_spring };

/// How a bond that crosses a particle outline gets its stiffness.
///  - phase: the interface's modulus over the whole bond (an interface phase of its own, as the
///    reference study's lattice has it);
///  - series: its segments in series, each with its own phase's modulus, cut where the bond
///    crosses the outlines (lattice/series_bond.h): the lattice then converges to the continuum
///    of the same particles and bridges.
enum class InterfaceBonds { phase, series };

/// Elastic properties of one phase's bonds.
struct PhaseProperties {
  double youngs_modulus = 1e9;  // E [Pa]
  double poisson_ratio = 0.25;  // ν of the bond material: only the Timoshenko shear modulus uses it
  double strength = 0;          // normal-force threshold [N]; 0: none (no overstress check)
};

struct LemModel {
  BondElement element = BondElement::euler_bernoulli_beam;
  PhaseProperties particle;   // bonds inside a particle (k^p)
  PhaseProperties matrix;     // bonds inside the matrix (k^m)
  PhaseProperties interface;  // particle–matrix and particle–particle contact bonds
  InterfaceBonds interface_bonds = InterfaceBonds::phase;
  // Series bonds: the particle–matrix adherence, a compliance of each outline a bond crosses,
  // as a layer of normal stiffness k_i per unit area [Pa/m] (shear: k_i·α for facet springs,
  // k_i/(2(1+ν)) for beams); 0: perfect adherence (no compliance). With series bonds the
  // interface's modulus is that of the overlap of two touching outlines (a contact's lens).
  double interface_stiffness = 0;
  // Beams: section height h = beam_height_ratio · L, or the Voronoi facet width if 0.
  double beam_height_ratio = 0;
  // Facet springs: shear stiffness α·E·A/L.
  double shear_ratio = 1;  // α
  // The out-of-plane thickness t of a 2D lattice is the geometry's (LatticeGeometry::thickness).
};

enum class LoadKind { displacement, force };

/// One prescribed component on a named boundary set: displacement value [m or rad] of each node,
/// or total force [N or N·m] shared equally among the set's nodes.
struct BoundaryCondition {
  BoundaryCondition() = default;
  BoundaryCondition(std::string set_name, int component_index, LoadKind load_kind,
                    double load_value, std::vector<double> value_gradient = {})
      : set(std::move(set_name)),
        component(component_index),
        kind(load_kind),
        value(load_value),
        gradient(std::move(value_gradient)) {}

  std::string set;    // "bottom", "top", "left", "right", or "corner" (the bottom-left-most node)
  int component = 0;  // 0 = x, 1 = y, (2 = z in 3D), then rotations
  LoadKind kind = LoadKind::displacement;
  double value = 0;
  // Displacement only, optional: each node gets value + Σ_k gradient[k]·x_k (an affine field on
  // the set, as the patch test and the calibration impose); empty: the same value everywhere.
  std::vector<double> gradient;
};

struct SolverParameters {
  std::string solver = "cg";             // "cg" (Belos) or "direct" (Amesos2)
  std::string preconditioner = "muelu";  // "muelu", "jacobi" or "none"
  double tolerance = 1e-8;               // relative residual target
  int max_iterations = 2000;
  std::string xml_file;            // optional Teuchos XML with MueLu (and Belos) parameters
  bool allow_unconverged = false;  // report instead of exit 3
  /// CG's start: "affine" (the nearer in energy of the prescribed displacements' affine field
  /// and those displacements alone, see solve_lem) or "zero".
  std::string initial_guess = "affine";
  /// MueLu's own amalgamation and strength graph instead of forcechain's (the same graph,
  /// slower: lattice/detail/muelu_preconditioner.h); for checking the two against each other.
  bool muelu_reference_graph = false;
  /// MueLu's own finest level (Tpetra's scalar products, Ifpack2's Chebyshev) instead of
  /// forcechain's on node blocks, 3 × 3 in 2D and 6 × 6 in 3D (the same preconditioner, slower:
  /// lattice/detail/fine_level.h); for checking the two against each other.
  bool muelu_fine_level = false;
  /// MueLu's V-cycle deflated by the particles' rigid-body motions, an exact coarse space
  /// (lattice/detail/particle_coarse_space.h), on one rank: "on", "off", or "auto" (on in 3D,
  /// where it halves the iterations; in 2D the hierarchy already holds the particles' motions).
  std::string particle_coarse_space = "auto";
};

}  // namespace forcechain::lattice
