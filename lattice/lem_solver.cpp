// Assembly of the LEM system by contiguous node blocks, boundary conditions, rigid-body
// near-nullspace, and the checks after the solve (physics.md §2, design.md "Numerical rules").
// Plain C++ and MPI: the Trilinos part is lattice/trilinos_solve.cpp.
#include "lattice/lem_solver.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "lattice/postprocess.h"

namespace forcechain::lattice {
namespace {

struct NodeBlock {
  long long first = 0, count = 0;
};

// Rank r owns nodes [r·N/P + min(r, N%P), ...): the same split as Tpetra's contiguous map
// built from these local counts.
NodeBlock node_block(long long nodes, int rank, int size) {
  const long long base = nodes / size, extra = nodes % size;
  NodeBlock block;
  block.count = base + (rank < extra ? 1 : 0);
  block.first = rank * base + std::min<long long>(rank, extra);
  return block;
}

std::string known_sets(const std::map<std::string, std::vector<int>>& sets) {
  std::string names;
  for (const auto& [name, nodes] : sets) names += (names.empty() ? "" : ", ") + name;
  if (sets.find("corner") == sets.end())
    names += (names.empty() ? "" : ", ") + std::string("corner");
  return names;
}

template <int dim>
std::vector<int> boundary_set(const LatticeGeometry<dim>& lattice, const std::string& name) {
  auto it = lattice.boundary_nodes.find(name);
  if (it != lattice.boundary_nodes.end()) return it->second;
  if (name == "corner") {
    // lem_model.h: "corner" is the bottom-left-most node; derived when the mesh gave none.
    auto bottom = lattice.boundary_nodes.find("bottom");
    if (bottom != lattice.boundary_nodes.end() && !bottom->second.empty()) {
      int best = bottom->second.front();
      for (int n : bottom->second)
        if (lattice.node_position[n][0] < lattice.node_position[best][0]) best = n;
      return {best};
    }
  }
  throw InputError(
      "lem: boundary condition on set \"" + name +
      "\": no such node set in the lattice (known: " + known_sets(lattice.boundary_nodes) + ")");
}

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

namespace detail {

template <int dim>
std::vector<double> affine_initial_guess(const std::vector<Vec<dim>>& node_position,
                                         const std::vector<char>& fixed,
                                         const std::vector<double>& prescribed,
                                         long long first_node, long long node_count) {
  constexpr int dpn = dofs_per_node<dim>;
  const long long nodes = static_cast<long long>(node_position.size());
  if (static_cast<long long>(fixed.size()) != nodes * dpn || fixed.size() != prescribed.size() ||
      first_node < 0 || first_node + node_count > nodes)
    throw std::logic_error("affine_initial_guess: fixed, prescribed and the node range disagree");
  // u_c(x) = a_c + G_c·(x − x̄_c) per component c, x̄_c the mean position of its fixed DOFs
  // (centred, so that the fit is well conditioned and the minimum-norm fit of points on one
  // line is the mean value along it).
  std::array<double, dim> offset{};
  std::array<Vec<dim>, dim> gradient{}, centre{};
  for (int c = 0; c < dim; ++c) {
    gradient[c].setZero();
    centre[c].setZero();
    long long count = 0;
    for (long long n = 0; n < nodes; ++n)
      if (fixed[n * dpn + c]) {
        centre[c] += node_position[n];
        ++count;
      }
    if (count == 0) continue;
    centre[c] /= static_cast<double>(count);
    Eigen::MatrixXd design(count, dim + 1);
    Eigen::VectorXd values(count);
    long long row = 0;
    for (long long n = 0; n < nodes; ++n)
      if (fixed[n * dpn + c]) {
        design(row, 0) = 1;
        design.block<1, dim>(row, 1) = (node_position[n] - centre[c]).transpose();
        values[row++] = prescribed[n * dpn + c];
      }
    // The normal equations are (dim+1)²; a complete orthogonal decomposition gives the
    // minimum-norm fit when the points lie on a line (or are one point).
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> fit(design.transpose() * design);
    fit.setThreshold(1e-12);
    const Eigen::VectorXd coefficients = fit.solve(design.transpose() * values);
    offset[c] = coefficients[0];
    gradient[c] = coefficients.template tail<dim>();
  }
  std::vector<double> guess(static_cast<std::size_t>(node_count * dpn), 0.0);
  for (long long i = 0; i < node_count; ++i) {
    const long long n = first_node + i;
    for (int c = 0; c < dim; ++c)
      guess[i * dpn + c] = offset[c] + gradient[c].dot(node_position[n] - centre[c]);
    // The rotation of the affine field, ½ curl u: ∂u_c/∂x_d = gradient[c][d].
    if constexpr (dim == 2) {
      guess[i * dpn + 2] = 0.5 * (gradient[1][0] - gradient[0][1]);
    } else {
      guess[i * dpn + 3] = 0.5 * (gradient[2][1] - gradient[1][2]);
      guess[i * dpn + 4] = 0.5 * (gradient[0][2] - gradient[2][0]);
      guess[i * dpn + 5] = 0.5 * (gradient[1][0] - gradient[0][1]);
    }
    for (int k = 0; k < dpn; ++k)
      if (fixed[n * dpn + k]) guess[i * dpn + k] = prescribed[n * dpn + k];
  }
  return guess;
}

template std::vector<double> affine_initial_guess<2>(const std::vector<Vec<2>>&,
                                                     const std::vector<char>&,
                                                     const std::vector<double>&, long long,
                                                     long long);
template std::vector<double> affine_initial_guess<3>(const std::vector<Vec<3>>&,
                                                     const std::vector<char>&,
                                                     const std::vector<double>&, long long,
                                                     long long);

}  // namespace detail

template <int dim>
LatticeSolution<dim> solve_lem_displacements(const LatticeGeometry<dim>& lattice,
                                             const BondStiffnessFunction<dim>& stiffness,
                                             const std::vector<BoundaryCondition>& conditions,
                                             const SolverParameters& parameters, MPI_Comm comm,
                                             Timings& timings, const Reporter& reporter,
                                             const LatticeSolution<dim>* given_start) {
  constexpr int dpn = dofs_per_node<dim>;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const long long nodes = static_cast<long long>(lattice.nodes());
  const long long dofs = nodes * dpn;
  require_input(nodes > 0, "lem: the lattice has no nodes");
  require_input(dofs <= std::numeric_limits<int>::max(),
                "lem: the lattice has " + std::to_string(dofs) +
                    " DOFs, more than the solver's 32-bit indices allow (2^31 - 1)");

  detail::DistributedSystem system;
  {
    ScopedTimer timer(timings, "lem.assemble");

    // Boundary conditions, replicated (every rank checks the same input and agrees).
    std::vector<char> fixed(dofs, 0);
    std::vector<double> prescribed(dofs, 0.0), load(dofs, 0.0);
    for (const auto& bc : conditions) {
      require_input(bc.component >= 0 && bc.component < dpn,
                    "lem: boundary condition on set \"" + bc.set + "\": component " +
                        std::to_string(bc.component) + " is out of range (expected 0.." +
                        std::to_string(dpn - 1) + ": " +
                        (dim == 2 ? "u_x, u_y, θ" : "u_x, u_y, u_z, θ_x, θ_y, θ_z") + ")");
      require_input(std::isfinite(bc.value), "lem: boundary condition on set \"" + bc.set +
                                                 "\": value " + format(bc.value) +
                                                 " is not finite");
      require_input(bc.gradient.size() <= std::size_t(dim) &&
                        (bc.gradient.empty() || bc.kind == LoadKind::displacement),
                    "lem: boundary condition on set \"" + bc.set +
                        "\": a gradient needs a displacement and at most one entry per axis");
      const std::vector<int> set = boundary_set(lattice, bc.set);
      require_input(!set.empty(),
                    "lem: boundary condition on set \"" + bc.set + "\": the set is empty");
      for (int n : set) {
        require_input(n >= 0 && n < nodes, "lem: set \"" + bc.set + "\" names node " +
                                               std::to_string(n) + " of a lattice of " +
                                               std::to_string(nodes) + " nodes");
        const long long dof = static_cast<long long>(n) * dpn + bc.component;
        if (bc.kind == LoadKind::displacement) {
          double value = bc.value;
          for (std::size_t k = 0; k < bc.gradient.size() && k < std::size_t(dim); ++k)
            value += bc.gradient[k] * lattice.node_position[n][int(k)];
          require_input(
              !fixed[dof] || prescribed[dof] == value,
              "lem: node " + std::to_string(n) + " component " + std::to_string(bc.component) +
                  " is prescribed twice with different values (" + format(prescribed[dof]) +
                  " and " + format(value) + ", the second from set \"" + bc.set + "\")");
          fixed[dof] = 1;
          prescribed[dof] = value;
        } else {
          load[dof] += bc.value / static_cast<double>(set.size());
        }
      }
    }

    // Bonds of each owned node; each rank assembles its own rows only (no off-rank insertion),
    // so a bond between two ranks' nodes is evaluated by both.
    const NodeBlock block = node_block(nodes, rank, size);
    auto owned = [&](long long n) { return n >= block.first && n < block.first + block.count; };
    // The owned nodes' neighbours (themselves included), ascending, as one CSR: a vector per
    // node was 0.8M allocations at 2.5M DOF.
    std::vector<std::size_t> adjacent_start(block.count + 1, 1);  // 1: the node itself
    adjacent_start[0] = 0;
    std::vector<std::size_t> touching;  // bonds with at least one owned node
    for (std::size_t b = 0; b < lattice.bonds(); ++b) {
      const auto [na, nb] = lattice.bond_nodes[b];
      require_input(na >= 0 && na < nodes && nb >= 0 && nb < nodes && na != nb,
                    "lem: bond " + std::to_string(b) + " joins nodes " + std::to_string(na) +
                        " and " + std::to_string(nb) + " (lattice of " + std::to_string(nodes) +
                        " nodes)");
      if (owned(na)) ++adjacent_start[na - block.first + 1];
      if (owned(nb)) ++adjacent_start[nb - block.first + 1];
      if (owned(na) || owned(nb)) touching.push_back(b);
    }
    for (long long i = 0; i < block.count; ++i) adjacent_start[i + 1] += adjacent_start[i];
    std::vector<int> adjacent(adjacent_start[block.count]);
    {
      std::vector<std::size_t> next(adjacent_start.begin(), adjacent_start.end() - 1);
      for (long long i = 0; i < block.count; ++i)
        adjacent[next[i]++] = static_cast<int>(block.first + i);
      for (std::size_t b : touching) {
        const auto [na, nb] = lattice.bond_nodes[b];
        if (owned(na)) adjacent[next[na - block.first]++] = nb;
        if (owned(nb)) adjacent[next[nb - block.first]++] = na;
      }
      // Sorted, and a pair bonded twice listed once (compacted in place).
      std::size_t kept = 0;
      for (long long i = 0; i < block.count; ++i) {
        const auto first = adjacent.begin() + std::ptrdiff_t(adjacent_start[i]),
                   last = adjacent.begin() + std::ptrdiff_t(adjacent_start[i + 1]);
        std::sort(first, last);
        const auto end = std::unique(first, last);
        adjacent_start[i] = kept;
        kept = std::size_t(std::copy(first, end, adjacent.begin() + std::ptrdiff_t(kept)) -
                           adjacent.begin());
      }
      adjacent_start[block.count] = kept;
      adjacent.resize(kept);
    }

    // The full block rows (node row a holds the DOFs of each of its adjacent nodes), assembled
    // straight into the system's arrays; the Dirichlet elimination below compacts them in place.
    const std::size_t rows = static_cast<std::size_t>(block.count) * dpn;
    std::vector<std::size_t> start(rows + 1, 0);
    for (long long i = 0; i < block.count; ++i)
      for (int k = 0; k < dpn; ++k)
        start[i * dpn + k + 1] = (adjacent_start[i + 1] - adjacent_start[i]) * dpn;
    for (std::size_t r = 0; r < rows; ++r) start[r + 1] += start[r];
    system.value.assign(start.back(), 0.0);
    for (std::size_t b : touching) {
      const BondMatrix<dim> k = stiffness(b);
      const std::array<int, 2> ends = lattice.bond_nodes[b];
      for (int e = 0; e < 2; ++e) {
        if (!owned(ends[e])) continue;
        const long long node = ends[e] - block.first;
        const auto first = adjacent.begin() + std::ptrdiff_t(adjacent_start[node]),
                   last = adjacent.begin() + std::ptrdiff_t(adjacent_start[node + 1]);
        for (int f = 0; f < 2; ++f) {
          const std::size_t slot = std::size_t(std::lower_bound(first, last, ends[f]) - first);
          for (int i = 0; i < dpn; ++i) {
            double* row = system.value.data() + start[node * dpn + i] + slot * dpn;
            for (int j = 0; j < dpn; ++j) row[j] += k(e * dpn + i, f * dpn + j);
          }
        }
      }
    }

    // Dirichlet by symmetric elimination: K_ij g_j moves to the right-hand side and constrained
    // rows and columns leave the matrix, except the diagonal. That diagonal keeps K_ii (so the
    // unscaled rows stay of one magnitude and the Jacobi-scaled row becomes exactly 1), with
    // b_i = K_ii g_i. Entries only leave, so the rows are compacted in place (write ≤ read).
    system.global_rows = dofs;
    system.first_row = block.first * dpn;
    system.dofs_per_node = dpn;
    system.row_start.assign(rows + 1, 0);
    system.column = detail::SolverArray<int>(start.back());
    system.rhs.assign(rows, 0.0);
    std::size_t kept = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      const long long grow = system.first_row + static_cast<long long>(r);
      const long long node = grow / dpn;
      const int* list = adjacent.data() + adjacent_start[node - block.first];
      const auto column_of = [&](std::size_t e) {
        const std::size_t k = e - start[r];
        return static_cast<long long>(list[k / dpn]) * dpn + static_cast<long long>(k % dpn);
      };
      double diagonal = 0, rhs = load[grow];
      for (std::size_t e = start[r]; e < start[r + 1]; ++e) {
        const long long gcol = column_of(e);
        if (gcol == grow)
          diagonal = system.value[e];
        else if (fixed[gcol])
          rhs -= system.value[e] * prescribed[gcol];
      }
      if (!(diagonal > 0) || !std::isfinite(diagonal))
        throw NumericalError(
            "lem: node " + std::to_string(node) + " component " + std::to_string(grow % dpn) +
            ": stiffness diagonal " + format(diagonal) +
            " (a node without bonds or a non-positive bond stiffness): the system is singular");
      if (fixed[grow]) {
        system.column[kept] = static_cast<int>(grow);
        system.value[kept++] = diagonal;
        system.rhs[r] = diagonal * prescribed[grow];
      } else {
        for (std::size_t e = start[r]; e < start[r + 1]; ++e) {
          const long long gcol = column_of(e);
          if (fixed[gcol] || system.value[e] == 0.0) continue;
          system.column[kept] = static_cast<int>(gcol);
          system.value[kept++] = system.value[e];
        }
        system.rhs[r] = rhs;
      }
      system.row_start[r + 1] = kept;
    }
    system.column.shrink(kept);
    system.value.shrink(kept);

    // Candidate starts for CG (the one nearer the solution in the energy norm is taken): the
    // affine field of the prescribed displacements, for a uniform strain most of the
    // displacement (at k^p/k^m = 100, 39 against 43 iterations on the reference sample of 5000
    // particles), and the prescribed displacements alone, a safeguard for conditions whose
    // affine fit is far from the solution (never nearer on the cemented samples, up to
    // k^p/k^m = 10^6, where the affine field's error energy was 1 % of the other's).
    require_input(parameters.initial_guess == "affine" || parameters.initial_guess == "zero",
                  "lem: initial guess \"" + parameters.initial_guess +
                      "\" is not known (expected affine or zero)");
    // This rank's rows: the prescribed value on a constrained DOF, free(node, k) elsewhere.
    const auto with_prescribed = [&](const auto& free) {
      std::vector<double> guess(rows);
      for (std::size_t r = 0; r < rows; ++r) {
        const long long grow = system.first_row + static_cast<long long>(r);
        guess[r] = fixed[grow] ? prescribed[grow] : free(grow / dpn, int(grow % dpn));
      }
      return guess;
    };
    if (parameters.initial_guess == "affine") {
      system.initial_guesses.push_back(detail::affine_initial_guess(
          lattice.node_position, fixed, prescribed, block.first, block.count));
      system.initial_guess_names.push_back("the affine field of the prescribed displacements");
      system.initial_guesses.push_back(with_prescribed([](long long, int) { return 0.0; }));
      system.initial_guess_names.push_back("the prescribed displacements");
    }
    if (given_start) {
      require_input(given_start->displacement.size() == std::size_t(nodes) &&
                        given_start->rotation.size() == std::size_t(nodes),
                    "lem: the starting solution has " +
                        std::to_string(given_start->displacement.size()) + " nodes, the lattice " +
                        std::to_string(nodes));
      system.initial_guesses.push_back(with_prescribed([&](long long node, int k) {
        return k < dim ? given_start->displacement[node][k] : given_start->rotation[node][k - dim];
      }));
      system.initial_guess_names.push_back("the given solution");
    }

    // Rigid-body modes about the lattice centroid (near-nullspace for MueLu's aggregation):
    // dim translations, then the rotations (1 in 2D, 3 in 3D) with their rotational DOF.
    Vec<dim> centroid = Vec<dim>::Zero();
    for (const auto& x : lattice.node_position) centroid += x;
    centroid /= static_cast<double>(nodes);
    constexpr int rotations = dim == 2 ? 1 : 3;
    system.near_nullspace.assign(dim + rotations, std::vector<double>(rows, 0.0));
    system.node_coordinates.assign(dim, std::vector<double>(block.count));
    if (!lattice.node_particle.empty())
      system.node_particle.assign(lattice.node_particle.begin() + block.first,
                                  lattice.node_particle.begin() + block.first + block.count);
    for (long long i = 0; i < block.count; ++i) {
      const Vec<dim> r = lattice.node_position[block.first + i] - centroid;
      for (int d = 0; d < dim; ++d) system.node_coordinates[d][i] = r[d];
      for (int d = 0; d < dim; ++d) system.near_nullspace[d][i * dpn + d] = 1;
      if constexpr (dim == 2) {
        system.near_nullspace[2][i * dpn + 0] = -r[1];
        system.near_nullspace[2][i * dpn + 1] = r[0];
        system.near_nullspace[2][i * dpn + 2] = 1;
      } else {
        for (int axis = 0; axis < 3; ++axis) {
          Vec<3> e = Vec<3>::Zero();
          e[axis] = 1;
          const Vec<3> u = e.cross(Vec<3>(r[0], r[1], r[2]));
          auto& mode = system.near_nullspace[3 + axis];
          for (int d = 0; d < 3; ++d) mode[i * dpn + d] = u[d];
          mode[i * dpn + 3 + axis] = 1;
        }
      }
    }
  }
  timings.record_memory("lem.assemble");

  detail::LinearSolveResult result =
      detail::solve_distributed(std::move(system), parameters, comm, timings, reporter);

  LatticeSolution<dim> solution;
  {
    ScopedTimer timer(timings, "lem.postprocess");
    // Replicate the solution: every rank holds the whole lattice.
    std::vector<int> counts(size), offsets(size, 0);
    for (int r = 0; r < size; ++r)
      counts[r] = static_cast<int>(node_block(nodes, r, size).count * dpn);
    for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<double> u(dofs);
    MPI_Allgatherv(result.x.data(), static_cast<int>(result.x.size()), MPI_DOUBLE, u.data(),
                   counts.data(), offsets.data(), MPI_DOUBLE, comm);

    for (long long i = 0; i < dofs; ++i)
      if (!std::isfinite(u[i]))
        throw NumericalError("lem: the solution is not finite at node " + std::to_string(i / dpn) +
                             " (component " + std::to_string(i % dpn) + ", value " + format(u[i]) +
                             ") after " + std::to_string(result.iterations) + " iterations of " +
                             result.description);

    solution.displacement.resize(nodes);
    solution.rotation.resize(nodes);
    for (long long n = 0; n < nodes; ++n) {
      for (int d = 0; d < dim; ++d) solution.displacement[n][d] = u[n * dpn + d];
      for (int d = 0; d < LatticeSolution<dim>::rotations; ++d)
        solution.rotation[n][d] = u[n * dpn + dim + d];
    }
  }
  solution.iterations = result.iterations;
  solution.relative_residual = result.relative_residual;
  solution.converged = result.relative_residual <= parameters.tolerance;
  solution.solver_description = result.description;

  std::ostringstream figures;
  figures << result.iterations << " iterations, true relative residual " << result.relative_residual
          << (solution.converged
                  ? " (converged)"
                  : " (NOT converged: tolerance " + format(parameters.tolerance) + ")");
  reporter.message("lem", figures.str());
  if (!solution.converged && !parameters.allow_unconverged)
    throw NumericalError("lem: no convergence: true relative residual " +
                         format(result.relative_residual) + " after " +
                         std::to_string(result.iterations) + " iterations (tolerance " +
                         format(parameters.tolerance) + ", " + result.description +
                         "); a scene may allow this explicitly (allow_unconverged)");
  return solution;
}

template LatticeSolution<2> solve_lem_displacements<2>(const LatticeGeometry<2>&,
                                                       const BondStiffnessFunction<2>&,
                                                       const std::vector<BoundaryCondition>&,
                                                       const SolverParameters&, MPI_Comm, Timings&,
                                                       const Reporter&, const LatticeSolution<2>*);
template LatticeSolution<3> solve_lem_displacements<3>(const LatticeGeometry<3>&,
                                                       const BondStiffnessFunction<3>&,
                                                       const std::vector<BoundaryCondition>&,
                                                       const SolverParameters&, MPI_Comm, Timings&,
                                                       const Reporter&, const LatticeSolution<3>*);

template <int dim>
LatticeSolution<dim> solve_lem(const LatticeGeometry<dim>& lattice, const LemModel& model,
                               const std::vector<BoundaryCondition>& conditions,
                               const SolverParameters& parameters, MPI_Comm comm, Timings& timings,
                               const Reporter& reporter, const LatticeSolution<dim>* start) {
  const BondStiffnessFunction<dim> stiffness = [&](std::size_t bond) {
    return bond_stiffness(lattice, bond, model);
  };
  LatticeSolution<dim> solution = solve_lem_displacements(
      lattice, stiffness, conditions, parameters, comm, timings, reporter, start);
  ScopedTimer timer(timings, "lem.postprocess");
  postprocess(lattice, model, solution);
  return solution;
}

template LatticeSolution<2> solve_lem<2>(const LatticeGeometry<2>&, const LemModel&,
                                         const std::vector<BoundaryCondition>&,
                                         const SolverParameters&, MPI_Comm, Timings&,
                                         const Reporter&, const LatticeSolution<2>*);
template LatticeSolution<3> solve_lem<3>(const LatticeGeometry<3>&, const LemModel&,
                                         const std::vector<BoundaryCondition>&,
                                         const SolverParameters&, MPI_Comm, Timings&,
                                         const Reporter&, const LatticeSolution<3>*);

}  // namespace forcechain::lattice
