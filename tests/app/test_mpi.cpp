// `mpirun -np 2 forcechain run` distributes the LEM assembly and solve and must give the serial
// answer to solver tolerance (design.md, numerical rules), writing its output once.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/summary.h"
#include "io/hdf5_file.h"

namespace fs = std::filesystem;

namespace {

int run(const std::string& command) {
  const int status = std::system((command + " 2>/dev/null >/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

forcechain::Summary summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  std::stringstream s;
  s << in.rdbuf();
  return forcechain::Summary::from_json(s.str());
}

// Runs a test scene serially and on two ranks under a fresh directory (base/serial, base/np2).
fs::path run_serial_and_on_two_ranks(const std::string& scene_name) {
  const fs::path base = fs::temp_directory_path() /
                        ("forcechain-mpi-" + scene_name + "-" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::string scene = std::string(TEST_SCENES) + "/" + scene_name + ".prm";
  const std::string bin = FORCECHAIN_BIN;
  EXPECT_EQ(run(bin + " run " + scene + " --quiet --output " + (base / "serial").string()), 0);
  EXPECT_EQ(run(std::string(MPIEXEC) + " -np 2 --oversubscribe " + bin + " run " + scene +
                " --quiet --output " + (base / "np2").string()),
            0);
  return base;
}

// max |a − b| / max |a| over a dataset of both runs' results.h5.
double relative_max_difference(const fs::path& base, const std::string& dataset) {
  const auto read = [&](const char* run) {
    return forcechain::io::H5File::open_read((base / run / "results.h5").string())
        .read<double>(dataset)
        .values;
  };
  const auto a = read("serial"), b = read("np2");
  EXPECT_EQ(a.size(), b.size()) << dataset;
  if (a.size() != b.size()) return 1;
  double max_a = 0, max_diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    max_a = std::max(max_a, std::abs(a[k]));
    max_diff = std::max(max_diff, std::abs(a[k] - b[k]));
  }
  return max_diff / max_a;
}

TEST(Mpi, TwoRanksGiveTheSerialSolution) {
  const fs::path base = run_serial_and_on_two_ranks("small-lem");
  if (HasFailure()) return;
  const auto serial = summary(base / "serial"), parallel = summary(base / "np2");
  EXPECT_EQ(parallel.number("mpi_ranks"), 2);
  EXPECT_EQ(parallel.number("lattice.nodes"), serial.number("lattice.nodes"));
  // Both solves stop at a relative residual of 1e-10; the figures agree to well within 1e-7.
  for (const char* key : {"lem.boundary_stress_yy", "lem.elastic_energy", "lem.mean_stress.yy"})
    EXPECT_NEAR(parallel.number(key), serial.number(key), 1e-7 * std::abs(serial.number(key)))
        << key;

  EXPECT_LT(relative_max_difference(base, "/lem/displacement"), 1e-7);
  // Written once: no leftovers of a second writer.
  for (const auto& entry : fs::directory_iterator(base / "np2"))
    EXPECT_NE(entry.path().extension(), ".partial");
  fs::remove_all(base);
}

// The 3D lattice (6 DOF per node, 6 x 6 node blocks distributed over the ranks) of deposited
// spheres with bridges, beams under vertical compression.
TEST(Mpi, TwoRanksGiveTheSerial3DSolution) {
  const fs::path base = run_serial_and_on_two_ranks("small-lem-3d");
  if (HasFailure()) return;
  const auto serial = summary(base / "serial"), parallel = summary(base / "np2");
  EXPECT_EQ(parallel.number("mpi_ranks"), 2);
  EXPECT_EQ(parallel.number("dim"), 3);
  EXPECT_EQ(parallel.number("lattice.nodes"), serial.number("lattice.nodes"));
  EXPECT_EQ(parallel.number("lattice.dofs"), 6 * serial.number("lattice.nodes"));
  // As in 2D: both solves stop at a relative residual of 1e-10, the figures agree to 1e-7.
  for (const char* key : {"lem.boundary_stress_zz", "lem.elastic_energy", "lem.mean_stress.zz"})
    EXPECT_NEAR(parallel.number(key), serial.number(key), 1e-7 * std::abs(serial.number(key)))
        << key;
  for (const char* dataset : {"/lem/displacement", "/lem/rotation", "/lem/node_stress"})
    EXPECT_LT(relative_max_difference(base, dataset), 1e-7) << dataset;
  for (const auto& entry : fs::directory_iterator(base / "np2"))
    EXPECT_NE(entry.path().extension(), ".partial");
  fs::remove_all(base);
}

// The continuum on the composite mesh (a shared triangulation, each rank assembling its
// cells; the stress at a lattice node from the rank owning the cell that holds it).
TEST(Mpi, TwoRanksGiveTheSerialCompositeContinuum) {
  const fs::path base = run_serial_and_on_two_ranks("small-composite");
  if (HasFailure()) return;
  const auto serial = summary(base / "serial"), parallel = summary(base / "np2");
  EXPECT_EQ(parallel.number("fem.dofs"), serial.number("fem.dofs"));
  // Energy and mean stress are set by the residual (1e-10 here); the node-by-node differences
  // with the lattice also carry the error of both solutions in their soft modes, which a
  // relative residual bounds only through the condition number (measured 2e-5 relative).
  for (const char* key : {"fem.elastic_energy", "fem.mean_stress.yy", "fem.mean_stress_vs_lattice"})
    EXPECT_NEAR(parallel.number(key), serial.number(key), 1e-7 * std::abs(serial.number(key)))
        << key;
  for (const char* key :
       {"fem.l2_error_vs_lattice.displacement", "fem.l2_error_vs_lattice.stress_yy",
        "fem.stress_yy_distribution.all.mean_fem"})
    EXPECT_NEAR(parallel.number(key), serial.number(key), 2e-4 * std::abs(serial.number(key)))
        << key;
  EXPECT_TRUE(fs::exists(base / "np2" / "fem.vtu"));
  fs::remove_all(base);
}

}  // namespace
