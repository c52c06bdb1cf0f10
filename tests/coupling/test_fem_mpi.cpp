// mpirun -np 2: the FEM distributed over the ranks gives the serial answer (each rank also solves
// the whole problem alone, on MPI_COMM_SELF) to the solver tolerance, on quadrilaterals and
// triangles; point values reach every rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include "fem_test_problems.h"

using namespace forcechain;
using namespace forcechain::coupling;
using namespace forcechain::coupling::test;

namespace {

void same_errors_distributed_and_serial(FemCellShape shape, int degree) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  EXPECT_EQ(ranks, 2);
  const Errors distributed = manufactured_errors(shape, degree, 3, MPI_COMM_WORLD);
  const Errors serial = manufactured_errors(shape, degree, 3, MPI_COMM_SELF);
  EXPECT_EQ(distributed.dofs, serial.dofs);
  EXPECT_NEAR(distributed.u, serial.u, 1e-6 * serial.u);
  EXPECT_NEAR(distributed.sigma, serial.sigma, 1e-6 * serial.sigma);
}

}  // namespace

TEST(FemMpi, Q2DistributedEqualsSerial) {
  same_errors_distributed_and_serial(FemCellShape::hypercube, 2);
}
TEST(FemMpi, P1DistributedEqualsSerial) {
  same_errors_distributed_and_serial(FemCellShape::simplex, 1);
}

TEST(FemMpi, PointValuesOnEveryRank) {
  const closed_form::Manufactured m = manufactured();
  FemElasticity<2> fem(manufactured_problem(m, FemCellShape::hypercube, 2, 4), MPI_COMM_WORLD);
  Timings timings;
  fem.run(timings);
  const std::vector<Vec<2>> points = {Vec<2>(0.1, 0.2), Vec<2>(0.5, 0.5), Vec<2>(0.9, 0.7)};
  const auto u = fem.displacement_at(points);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR((u[i] - m.u(points[i])).norm(), 0, 1e-4) << "point " << i;
}
