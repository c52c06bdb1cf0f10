#pragma once
// Assembly and solution of the LEM system K u = f (physics.md §2) on Tpetra, distributed by
// contiguous blocks of nodes; Belos CG + MueLu, or Amesos2 (KLU2). No Trilinos type appears
// here (design.md): the Trilinos code lives in lattice/trilinos_solve.cpp.
#include <mpi.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/lattice_geometry.h"
#include "core/lattice_solution.h"
#include "core/progress.h"
#include "core/timings.h"
#include "lattice/bond_stiffness.h"
#include "lattice/lem_model.h"

namespace forcechain::lattice {

/// Kokkos and Tpetra for the life of the object. Construct it after MPI_Init and destroy it
/// before MPI_Finalize (one per program, in main). If Tpetra is already initialised (by
/// deal.II, say), it does nothing.
class TrilinosScope {
 public:
  explicit TrilinosScope(MPI_Comm comm = MPI_COMM_WORLD);
  /// Passes the command line to Kokkos (--kokkos-... options).
  TrilinosScope(int* argc, char*** argv, MPI_Comm comm = MPI_COMM_WORLD);
  ~TrilinosScope();
  TrilinosScope(const TrilinosScope&) = delete;
  TrilinosScope& operator=(const TrilinosScope&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Solves the elastic lattice under `conditions` and post-processes the solution (bond forces,
/// node stresses, reactions: lattice/postprocess.h). Every rank holds the whole (replicated)
/// lattice and gets the whole solution; each rank assembles only the rows of its own block
/// of nodes. Steps are timed as lem.assemble, lem.setup, lem.solve, lem.postprocess.
///
/// Boundary conditions: a displacement condition fixes one component of every node of the set
/// (eliminated symmetrically); a force condition shares its total equally among the set's
/// nodes. Where both act on one DOF, the displacement wins (the force is then a reaction).
/// Sets are looked up in lattice.boundary_nodes; "corner", if absent there, is the node of
/// "bottom" with the smallest x.
///
/// CG starts from whichever is nearest the solution in the energy norm: the affine field of
/// the prescribed displacements, those displacements alone, or `start` if given (a solution of
/// the same lattice and conditions, e.g. solved to a looser tolerance).
///
/// Throws InputError (unknown set, component out of range, bad solver parameters, unreadable
/// XML file) and NumericalError (NaN/Inf, singular row, no convergence unless
/// parameters.allow_unconverged), on every rank alike.
template <int dim>
LatticeSolution<dim> solve_lem(const LatticeGeometry<dim>& lattice, const LemModel& model,
                               const std::vector<BoundaryCondition>& conditions,
                               const SolverParameters& parameters, MPI_Comm comm, Timings& timings,
                               const Reporter& reporter,
                               const LatticeSolution<dim>* start = nullptr);

/// The stiffness of one bond (global frame, DOF order of lattice/bond_stiffness.h).
template <int dim>
using BondStiffnessFunction = std::function<BondMatrix<dim>(std::size_t bond)>;

/// As solve_lem, with any bond element (calibration, tests), and without post-processing:
/// fills displacement, rotation and the solver figures only.
template <int dim>
LatticeSolution<dim> solve_lem_displacements(const LatticeGeometry<dim>& lattice,
                                             const BondStiffnessFunction<dim>& stiffness,
                                             const std::vector<BoundaryCondition>& conditions,
                                             const SolverParameters& parameters, MPI_Comm comm,
                                             Timings& timings, const Reporter& reporter,
                                             const LatticeSolution<dim>* start = nullptr);

namespace detail {

/// The initial displacement field for CG (DOF order of lattice/bond_stiffness.h, rows of nodes
/// [first_node, first_node + node_count)): per translational component, the affine function
/// of position fitted to that component's prescribed values in the least-squares sense (the
/// minimum-norm fit where they do not determine it, zero where there are none), the rotations
/// of that field (the skew part of its gradient), and the prescribed values themselves on the
/// constrained DOFs. Exact for a prescribed uniform strain. `fixed` and `prescribed` hold
/// every DOF of the lattice.
template <int dim>
std::vector<double> affine_initial_guess(const std::vector<Vec<dim>>& node_position,
                                         const std::vector<char>& fixed,
                                         const std::vector<double>& prescribed,
                                         long long first_node, long long node_count);

/// An array that the Tpetra matrix takes over as its storage without a copy: allocated by the
/// Trilinos side (a Kokkos view behind a type-erased owner; Tpetra refuses views of memory it
/// does not own), uninitialised. Move-only, so that no two systems share one. For T = size_t
/// (row starts), int (columns) and double (values).
template <class T>
class SolverArray {
 public:
  SolverArray() = default;
  explicit SolverArray(std::size_t size);  // uninitialised
  SolverArray(SolverArray&& other) noexcept { *this = std::move(other); }
  SolverArray& operator=(SolverArray&& other) noexcept {
    owner_ = std::move(other.owner_);
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    return *this;
  }
  SolverArray(const SolverArray&) = delete;
  SolverArray& operator=(const SolverArray&) = delete;

  void assign(std::size_t size, T value) {
    *this = SolverArray(size);
    std::fill(data_, data_ + size_, value);
  }
  /// Keeps the first `size` entries (the storage stays allocated).
  void shrink(std::size_t size) { size_ = std::min(size, size_); }

  std::size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  /// The Kokkos view that owns the storage (trilinos_solve.cpp only).
  const std::shared_ptr<void>& owner() const { return owner_; }

 private:
  std::shared_ptr<void> owner_;
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// A symmetric positive definite system distributed by contiguous rows: this rank's rows
/// [first_row, first_row + rhs.size()) in CSR form with global column indices, each row
/// ascending. The indices are 32-bit (global_rows < 2^31: 7·10^8 nodes, far beyond this
/// machine's memory), so that the solver can use the arrays in place as Tpetra's local ones.
struct DistributedSystem {
  long long global_rows = 0;
  long long first_row = 0;
  int dofs_per_node = 1;               // MueLu "number of equations"
  SolverArray<std::size_t> row_start;  // size local rows + 1
  SolverArray<int> column;             // global column of each entry, ascending in a row
  SolverArray<double> value;
  std::vector<double> rhs;  // this rank's rows
  /// Optional candidates for CG's initial guess (this rank's rows each) and their names: the
  /// solve starts from the one of least energy ½xᵀKx − bᵀx, or from zero if none is below 0.
  std::vector<std::vector<double>> initial_guesses;
  std::vector<std::string> initial_guess_names;
  std::vector<std::vector<double>> near_nullspace;  // this rank's rows of each mode (unscaled)
  /// Optional: each axis's coordinate of this rank's nodes (rows / dofs_per_node of them), for
  /// moving the coarse levels to one rank in parallel runs (see muelu_parameters).
  std::vector<std::vector<double>> node_coordinates;
  /// Optional: the particle of each of this rank's nodes, or −1 (the solver's particle coarse
  /// space, SolverParameters::particle_coarse_space).
  std::vector<int> node_particle;
  std::string label = "lem";  // prefix of the timer names (label.setup, label.solve)
};

struct LinearSolveResult {
  std::vector<double> x;  // this rank's rows
  int iterations = 0;
  double relative_residual = 0;  // true ‖b − A x‖/‖b‖ of the system as given (0 if b = 0)
  bool solver_converged = false;  // the iterative solver's own verdict (or direct solve done)
  std::string description;        // solver, preconditioner and key parameters
};

/// Symmetric Jacobi scaling, then Belos CG (MueLu / none) or Amesos2 KLU2 (with several
/// ranks the system is gathered to rank 0: the platform's Amesos2 is wrong in parallel).
/// Collective over comm; does not throw on non-convergence (the caller decides). The system is
/// taken by value and its matrix arrays become the Tpetra matrix's storage, uncopied (pass it
/// with std::move: a copy of the matrix was 0.65 GB of fresh memory at 2.5M DOF).
LinearSolveResult solve_distributed(DistributedSystem system, const SolverParameters& parameters,
                                    MPI_Comm comm, Timings& timings, const Reporter& reporter);

}  // namespace detail
}  // namespace forcechain::lattice
