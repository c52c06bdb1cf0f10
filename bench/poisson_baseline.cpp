// Baseline of the LEM size series (issue: solve time per DOF against a scalar problem):
// MueLu + CG on the 5-point Laplacian of an n×n grid with Dirichlet sides, through the same
// solve path as the lattice (lattice::detail::solve_distributed), so that the ratio measures
// what the lattice's three coupled DOFs per node cost. Prints one JSON line.
// Usage: bench_poisson_baseline UNKNOWNS [TOLERANCE] [XML] (bench/poisson-baseline.xml gives
// MueLu's own defaults, as lem-size-series uses).
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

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
    long long unknowns = argc > 1 ? std::atoll(argv[1]) : 100000;
    const double tolerance = argc > 2 ? std::atof(argv[2]) : 1e-8;
    const std::string xml_file = argc > 3 ? argv[3] : "";  // MueLu/Belos overrides
    const long long n = std::max<long long>(2, std::llround(std::sqrt(double(unknowns))));
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const long long rows = n * n;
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
    system.column = lattice::detail::SolverArray<int>(5 * local_rows);  // ≤ 5 per row
    system.value = lattice::detail::SolverArray<double>(5 * local_rows);
    std::size_t entries = 0;
    for (long long r = first; r < last; ++r) {
      const long long i = r % n, j = r / n;
      auto add = [&](long long c, double v) {
        system.column[entries] = static_cast<int>(c);
        system.value[entries++] = v;
      };
      // Ascending columns; missing neighbours are homogeneous Dirichlet values.
      if (j > 0) add(r - n, -1.0);
      if (i > 0) add(r - 1, -1.0);
      add(r, 4.0);
      if (i + 1 < n) add(r + 1, -1.0);
      if (j + 1 < n) add(r + n, -1.0);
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
