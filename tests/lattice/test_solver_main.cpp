// main of the solver tests: MPI, then Kokkos/Tpetra (TrilinosScope), then GoogleTest. Only rank 0
// prints; a test failing on any rank fails the program.
#include <gtest/gtest.h>
#include <mpi.h>

#include "lattice/lem_solver.h"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int code = 0;
  {
    forcechain::lattice::TrilinosScope trilinos(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) {
      auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
      delete listeners.Release(listeners.default_result_printer());
    }
    const int local = RUN_ALL_TESTS();
    MPI_Allreduce(&local, &code, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  }
  MPI_Finalize();
  return code;
}
