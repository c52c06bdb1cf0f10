// Baseline of the LEM size series (issue: solve time per DOF against a scalar problem):
// MueLu + CG on the 5-point Laplacian of an n×n grid (7-point of an n×n×n grid with --dim 3)
// with Dirichlet sides, through the same solve path as the lattice
// (lattice::detail::solve_distributed), so that the ratio measures what the lattice's three
// (six in 3D) coupled DOFs per node cost. Prints one JSON line.
// Usage: bench_poisson_baseline UNKNOWNS [TOLERANCE] [XML] [--dim 3] (bench/poisson-baseline.xml
// gives MueLu's own defaults, as lem-size-series uses).
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/allocator.h"
#include "core/progress.h"
#include "core/timings.h"
#include "lattice/lem_solver.h"

using namespace forcechain;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int code = 0;
  {
    lattice::TrilinosScope trilinos(MPI_COMM_WORLD);
    int dim = 2;
    std::vector<std::string> positional;
    for (int k = 1; k < argc; ++k) {
      if (std::string(argv[k]) == "--dim" && k + 1 < argc)
        dim = std::atoi(argv[++k]);
      else
        positional.emplace_back(argv[k]);
    }
    if (dim != 2 && dim != 3) {
      std::fprintf(stderr, "bench_poisson_baseline: --dim %d: expected 2 or 3\n", dim);
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    long long unknowns = positional.size() > 0 ? std::atoll(positional[0].c_str()) : 100000;
    const double tolerance = positional.size() > 1 ? std::atof(positional[1].c_str()) : 1e-8;
    const std::string xml_file = positional.size() > 2 ? positional[2] : "";  // overrides
    const long long n = std::max<long long>(2, std::llround(std::pow(double(unknowns), 1.0 / dim)));
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const long long rows = dim == 2 ? n * n : n * n * n;
    if (rows > std::numeric_limits<int>::max()) {
      std::fprintf(stderr, "bench_poisson_baseline: %lld unknowns exceed 2^31 - 1\n", rows);
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
    const long long first = rows * rank / size, last = rows * (rank + 1) / size;

    lattice::detail::DistributedSystem system;
    system.global_rows = rows;
    system.first_row = first;
    system.dofs_per_node = 1;
    system.label = "poisson";
    const std::size_t local_rows = std::size_t(last - first);
    system.row_start.assign(local_rows + 1, 0);
    const std::size_t stencil = 2 * std::size_t(dim) + 1;
    system.column = lattice::detail::SolverArray<int>(stencil * local_rows);
    system.value = lattice::detail::SolverArray<double>(stencil * local_rows);
    std::size_t entries = 0;
    for (long long r = first; r < last; ++r) {
      const long long i = r % n, j = (r / n) % n, k = r / (n * n);
      auto add = [&](long long c, double v) {
        system.column[entries] = static_cast<int>(c);
        system.value[entries++] = v;
      };
      // Ascending columns; missing neighbours are homogeneous Dirichlet values.
      if (dim == 3 && k > 0) add(r - n * n, -1.0);
      if (j > 0) add(r - n, -1.0);
      if (i > 0) add(r - 1, -1.0);
      add(r, 2.0 * dim);
      if (i + 1 < n) add(r + 1, -1.0);
      if (j + 1 < n) add(r + n, -1.0);
      if (dim == 3 && k + 1 < n) add(r + n * n, -1.0);
      system.row_start[std::size_t(r - first) + 1] = entries;
      system.rhs.push_back(1.0 / double(rows));
    }
    system.column.shrink(entries);
    system.value.shrink(entries);
    system.near_nullspace.assign(1, std::vector<double>(last - first, 1.0));

    lattice::SolverParameters parameters;
    parameters.tolerance = tolerance;
    parameters.max_iterations = 5000;
    parameters.xml_file = xml_file;
    Timings timings;
    Reporter quiet(true, rank == 0);
    const auto result = lattice::detail::solve_distributed(std::move(system), parameters,
                                                           MPI_COMM_WORLD, timings, quiet);
    if (rank == 0)
      std::printf(
          "{\"unknowns\": %lld, \"iterations\": %d, \"relative_residual\": %.3e, "
          "\"setup_seconds\": %.4f, \"solve_seconds\": %.4f, \"allocator\": \"%s\"}\n",
          rows, result.iterations, result.relative_residual, timings.get("poisson.setup"),
          timings.get("poisson.solve"), allocator_description().c_str());
    code = result.relative_residual <= tolerance ? 0 : 3;
  }
  MPI_Finalize();
  return code;
}
