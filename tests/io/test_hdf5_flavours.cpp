// forcechain_io uses the serial HDF5; deal.II (in the app) the OpenMPI one. Debian versions
// the two libraries' symbols, and forcechain_io is a shared library linked against the serial
// one, so both work side by side in one MPI executable whatever the link order (here the
// OpenMPI library comes first on the link line).
#include <gtest/gtest.h>
#include <mpi.h>

#include <filesystem>

#include "io/results_file.h"

double parallel_hdf5_round_trip(const char* path);
bool parallel_hdf5_is_parallel();

namespace forcechain::io {
namespace {

TEST(Hdf5Flavours, SerialResultsAndParallelHdf5InOneMpiProcess) {
  int argc = 0;
  char** argv = nullptr;
  MPI_Init(&argc, &argv);
  const auto dir = std::filesystem::temp_directory_path();
  const std::string serial = (dir / "forcechain_io_flavours_serial.h5").string();
  const std::string parallel = (dir / "forcechain_io_flavours_parallel.h5").string();

  EXPECT_TRUE(parallel_hdf5_is_parallel());
  EXPECT_EQ(parallel_hdf5_round_trip(parallel.c_str()), 42.5);

  Packing<3> p;
  p.add(Vec<3>(0.5, 0.5, 0.5), 0.25);
  ResultsView<3> view;
  view.packing = &p;
  write_results(serial, view);
  const auto q = read_packing_h5<3>(serial);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q.radius[0], 0.25);

  std::filesystem::remove(serial);
  std::filesystem::remove(parallel);
  MPI_Finalize();
}

}  // namespace
}  // namespace forcechain::io
