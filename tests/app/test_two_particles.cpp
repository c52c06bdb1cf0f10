// Two particles joined by a cementing bridge under vertical compression (issue: the spine's
// tests), disks in 2D and spheres in 3D: every bond that crosses the contact plane belongs to
// the pair, so the coarse-grained contact force must carry the whole applied load — normal
// force = −(top reaction) along the vertical (y in 2D, z in 3D), tangential force = 0 (the only
// horizontal support is one node) — to the solver's tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "command_runner.h"
#include "core/summary.h"
#include "io/hdf5_file.h"

namespace fs = std::filesystem;

namespace {

void expect_the_bridge_carries_the_load(const std::string& scene, int dim) {
  const fs::path out = forcechain::test::fresh_test_dir(scene);
  const auto r = forcechain::test::run_forcechain("run " + std::string(TEST_SCENES) + "/" + scene +
                                                  ".prm --quiet --output " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = forcechain::Summary::from_json(forcechain::test::read_text(out / "summary.json"));
  ASSERT_EQ(s.number("lattice.bridges"), 1);
  EXPECT_EQ(s.number("lattice.floating_clusters"), 0);

  const int vertical = dim - 1;
  const auto top = s.numbers("lem.reaction_force.top");
  const auto bottom = s.numbers("lem.reaction_force.bottom");
  ASSERT_EQ(top.size(), std::size_t(dim));
  ASSERT_LT(top[vertical], 0);  // the platen pushes down
  // The scenes solve to a relative residual of 1e-10: the reactions and the bond forces that
  // sum to the contact force balance to a few orders above it (measured 2.6e-10 in 3D).
  EXPECT_NEAR(bottom[vertical], -top[vertical], 1e-8 * std::abs(top[vertical]));

  const auto file = forcechain::io::H5File::open_read((out / "results.h5").string());
  const auto fn = file.read<double>("/contacts/lem/normal_force");
  const auto ft = file.read<double>("/contacts/lem/tangential_force");
  ASSERT_EQ(fn.values.size(), 1u);
  ASSERT_EQ(ft.values.size(), std::size_t(dim));  // one contact, C × dim
  EXPECT_NEAR(fn.values[0], -top[vertical], 1e-7 * std::abs(top[vertical]));
  double tangential = 0;
  for (double f : ft.values) tangential += f * f;
  EXPECT_LT(std::sqrt(tangential), 1e-7 * std::abs(top[vertical]));
  fs::remove_all(out);
}

// The analysis's particle stresses (physics.md §6) are reported for the loading axis, σ_yy in 2D
// and σ_zz in 3D: the macroscopic one is the LEM's mean stress of that axis, exactly.
void expect_particle_stresses_on_the_loading_axis(const std::string& scene, int dim) {
  const fs::path out = forcechain::test::fresh_test_dir(scene + "-analysis");
  std::string text = forcechain::test::read_text(fs::path(TEST_SCENES) / (scene + ".prm"));
  text = std::regex_replace(text, std::regex(R"((set Stages\s*=).*)"),
                            "$1 packing, lattice, lem, analysis");
  text = std::regex_replace(text, std::regex(R"((set File\s*=\s*)(\S+))"),
                            "$1" + std::string(TEST_SCENES) + "/$2");
  fs::create_directories(out);
  std::ofstream(out / "scene.prm") << text;
  const auto r = forcechain::test::run_forcechain("run " + (out / "scene.prm").string() +
                                                  " --quiet --output " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = forcechain::Summary::from_json(forcechain::test::read_text(out / "summary.json"));
  const std::string axis = dim == 2 ? "yy" : "zz", other = dim == 2 ? "zz" : "yy";
  EXPECT_EQ(s.number("analysis.particles.macroscopic_stress_" + axis),
            s.number("lem.mean_stress." + axis));
  EXPECT_TRUE(s.contains("analysis.particles.volume_weighted_stress_" + axis));
  EXPECT_FALSE(s.contains("analysis.particles.macroscopic_stress_" + other));
  fs::remove_all(out);
}

}  // namespace

// On the small cemented samples of the MPI tests, and on the two particles: a single contact
// and two equal particle pressures have no distribution to describe, which the analysis skips.
TEST(ParticleStresses, AreThoseOfTheLoadingAxis) {
  expect_particle_stresses_on_the_loading_axis("small-lem", 2);
  expect_particle_stresses_on_the_loading_axis("small-lem-3d", 3);
  expect_particle_stresses_on_the_loading_axis("two-particles", 2);
  expect_particle_stresses_on_the_loading_axis("two-spheres", 3);
}

TEST(TwoParticles, ContactForceOfTheBridgeEqualsTheAppliedLoad) {
  expect_the_bridge_carries_the_load("two-particles", 2);
}

// Two spheres one above the other (10 lattice nodes per d_min, about 2400 nodes after
// labelling), the bridge's 0.1 mm gap crossed by its matrix and by a few direct contact bonds.
TEST(TwoParticles, ContactForceOfTheBridgeBetweenTwoSpheresEqualsTheAppliedLoad) {
  expect_the_bridge_carries_the_load("two-spheres", 3);
}
