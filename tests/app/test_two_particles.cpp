// Two disks joined by a cementing bridge under vertical compression (issue: the spine's tests):
// every bond that crosses the contact plane belongs to the pair, so the coarse-grained contact
// force must carry the whole applied load — normal force = −(top reaction)_y, tangential
// force = 0 (the only horizontal support is one node) — to the solver's tolerance.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/summary.h"
#include "io/hdf5_file.h"

namespace fs = std::filesystem;

TEST(TwoParticles, ContactForceOfTheBridgeEqualsTheAppliedLoad) {
  const fs::path out = fs::temp_directory_path() / ("forcechain-two-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string command = std::string(FORCECHAIN_BIN) + " run " + TEST_SCENES +
                              "/two-particles.prm --quiet --output " + out.string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(out / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  const auto s = forcechain::Summary::from_json(text.str());
  ASSERT_EQ(s.number("lattice.bridges"), 1);
  EXPECT_EQ(s.number("lattice.floating_clusters"), 0);

  const auto top = s.numbers("lem.reaction_force.top");
  const auto bottom = s.numbers("lem.reaction_force.bottom");
  ASSERT_EQ(top.size(), 2u);
  ASSERT_LT(top[1], 0);  // the platen pushes down
  EXPECT_NEAR(bottom[1], -top[1], 1e-8 * std::abs(top[1]));

  const auto file = forcechain::io::H5File::open_read((out / "results.h5").string());
  const auto fn = file.read<double>("/contacts/lem/normal_force");
  const auto ft = file.read<double>("/contacts/lem/tangential_force");
  ASSERT_EQ(fn.values.size(), 1u);
  EXPECT_NEAR(fn.values[0], -top[1], 1e-7 * std::abs(top[1]));
  EXPECT_LT(std::hypot(ft.values[0], ft.values[1]), 1e-7 * std::abs(top[1]));
  fs::remove_all(out);
}
