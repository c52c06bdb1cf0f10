// The forcechain command as a user runs it: bad input gives exit 2 with one message naming the
// entry and no results; the quickstart scene runs and its figures obey the identities of
// physics.md §2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "command_runner.h"
#include "core/summary.h"

namespace fs = std::filesystem;

namespace {

using Result = forcechain::test::CommandResult;

Result run(const std::string& args, const std::string& prefix = "") {
  return forcechain::test::run_forcechain(args, prefix);
}
fs::path fresh_dir(const std::string& name) { return forcechain::test::fresh_test_dir(name); }
std::string read(const fs::path& p) { return forcechain::test::read_text(p); }

struct BadInput {
  const char* scene;
  const char* must_mention;       // the entry or file the message names
  const char* also_mention = "";  // and, where it matters, the value or limit
};

class BadScene : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadScene, ExitsWithCodeTwoNamingTheEntryAndWritesNoResults) {
  const auto& c = GetParam();
  const fs::path out = fresh_dir(c.scene);
  const auto r = run("run " + std::string(TEST_SCENES) + "/" + c.scene + " --output " +
                     out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.must_mention), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.also_mention), std::string::npos) << r.err;
  // Nothing written: the scene's entries are checked before the folder is made, and a stage
  // that fails later leaves it empty (every file is written whole at the end).
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << out;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, BadScene,
    ::testing::Values(
        BadInput{"unknown-entry.prm", "Particels"},
        BadInput{"bad-value.prm", "Nodes per minimum diameter"},
        BadInput{"missing-file.prm", "does-not-exist.csv"},
        BadInput{"bad-diameters.prm", "Maximum diameter"},
        BadInput{"missing-stage-input.prm", "lattice"},
        BadInput{"matrix-too-large.prm", "Matrix volume fraction"},
        BadInput{"overlapping-packing.prm", "overlapping"},
        BadInput{"fem-no-lattice.prm", "needs a lattice"}, BadInput{"fem-bad-degree.prm", "Degree"},
        BadInput{"fem-rotation-condition.prm", "Boundary conditions"},
        BadInput{"fem-calibration-missing.prm", "calibration stage"},
        BadInput{"fem-composite-quadrilaterals.prm", "Cell shape"},
        BadInput{"fem-composite-on-box.prm", "needs the packing"},
        BadInput{"fem-phases-without-lem.prm", "lem stage"},
        BadInput{"lattice-disk-too-large.prm", "Radius"},
        BadInput{"report-bad-cut-plane.prm", "Cut plane"}, BadInput{"depth-in-2d.prm", "Depth"},
        BadInput{"lattice-fcc-in-2d.prm", "Type"}, BadInput{"lattice-triangular-in-3d.prm", "Type"},
        // A target ρ^m beyond the pore space 1 − ρ^p of a 3D sample, or within it but beyond
        // what its bridges reach: the entry, its value and the limit.
        BadInput{"matrix-too-large-in-3d.prm", "\"Matrix volume fraction\" = 0.9 exceeds",
                 "the whole pore space, 1 − ρ^p ="},
        BadInput{"matrix-beyond-bridges-in-3d.prm", "\"Matrix volume fraction\" = 0.25 exceeds",
                 "\"Bridge maximum gap\" = 0 of the smaller diameter"},
        // The 2D-only entries set in 3D (at their defaults they are not errors: every resolved
        // 3D scene holds them), and a conforming lattice where none can be built.
        BadInput{"thickness-in-3d.prm", "lattice: \"Thickness\" = 0.01", "2D-only"},
        BadInput{"radius-in-3d.prm", "lattice: \"Radius\" = 0.3", "2D-only"},
        BadInput{"load-arc-in-3d.prm", "lattice: \"Load arc\" = 10", "2D-only"},
        BadInput{"conforming-in-3d.prm", "lattice: \"Pore boundaries\" = conforming", "2D-only"},
        BadInput{"conforming-triangular.prm", "lattice: \"Pore boundaries\" = conforming",
                 "only a random lattice"},
        BadInput{"fem-plane-stress-in-3d.prm", "fem: \"Plane\" = stress", "2D-only"},
        BadInput{"fem-thickness-in-3d.prm", "fem: \"Thickness\" = 0.01", "2D-only"},
        BadInput{"no-such-scene.prm", "no-such-scene.prm"}));

TEST(Command, UsageErrorsExitWithCodeTwo) {
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  EXPECT_EQ(run("run").exit_code, 2);
  EXPECT_EQ(run("run x.prm --threads zero").exit_code, 2);
}

TEST(Command, ParamsPrintsEveryStageWithDocumentation) {
  const fs::path out = fresh_dir("params");
  fs::create_directories(out);
  ASSERT_EQ(
      std::system((std::string(FORCECHAIN_BIN) + " params > " + (out / "p.prm").string()).c_str()),
      0);
  const std::string text = read(out / "p.prm");
  for (const char* s : {"subsection Packing", "subsection Lattice", "subsection LEM",
                        "subsection Output", "Matrix volume fraction", "set Stages"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
  fs::remove_all(out);
}

TEST(Lattice3D, BoxDomainBuildsTheBoxLatticeThroughTheStage) {
  // Domain = box in 3D: the random lattice's rejection distance is the bond length asked for
  // over the 3D ratio (1.51, lattice_builder.h), its cells fill the box (Σ V = box volume to
  // rounding), 6 DOFs per node; with Type = fcc every bond is one bond length.
  const fs::path out = fresh_dir("lattice-box-3d");
  const std::string scene = std::string(TEST_SCENES) + "/lattice-box-3d.prm";
  auto r = run("run " + scene + " --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto s = forcechain::Summary::from_json(read(out / "summary.json"));
  EXPECT_EQ(s.number("dim"), 3);
  EXPECT_EQ(s.text("lattice.type"), "random");
  EXPECT_NEAR(s.number("lattice.spacing"), 0.08 / 1.51, 1e-15);
  EXPECT_GT(s.number("lattice.nodes"), 300);
  EXPECT_EQ(s.number("lattice.dofs"), 6 * s.number("lattice.nodes"));
  EXPECT_NEAR(s.number("lattice.domain_volume"), 0.6 * 0.5 * 0.4, 1e-15);
  EXPECT_LT(std::abs(s.number("lattice.domain_volume_error")), 1e-12);
  // No facet at or below the degenerate tolerance, 1e-12 spacing².
  const double spacing_over_mean =
      s.number("lattice.spacing") / s.number("lattice.mean_bond_length");
  EXPECT_GT(s.number("lattice.smallest_facet_area"), 1e-12 * std::pow(spacing_over_mean, 2));
  // FCC in a box of whole layers (10, 8 and 6 of h/√2), so that the faces cut the cells in half.
  const std::string fcc = (out / "fcc.prm").string();
  std::ofstream(fcc) << read(scene)
                     << "subsection Lattice\n  set Type = fcc\n  set Box max = "
                        "0.565685424949238, 0.45254833995939037, 0.3394112549695428\nend\n";
  r = run("run " + fcc + " --output " + (out / "fcc").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  s = forcechain::Summary::from_json(read(out / "fcc" / "summary.json"));
  EXPECT_NEAR(s.number("lattice.mean_bond_length"), 0.08, 1e-12);
  // The facets at the faces are half rhombi: h²/(4√2) of h².
  EXPECT_NEAR(s.number("lattice.smallest_facet_area"), 1 / (4 * std::sqrt(2.0)), 1e-12);
  fs::remove_all(out);
}

TEST(Lattice3D, TheResolvedSceneWithEvery2dOnlyEntryAtItsDefaultRunsAgain) {
  // scene.resolved.prm sets every entry, Thickness, Radius, Load arc, Plane and Pore boundaries
  // (auto) included: at their defaults they are not the 2D-only errors, and the run repeats.
  const fs::path out = fresh_dir("lattice-fem-box-3d");
  auto r = run("run " + std::string(TEST_SCENES) + "/lattice-fem-box-3d.prm --output " +
               out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string resolved = read(out / "scene.resolved.prm");
  for (const char* entry : {"Thickness", "Radius", "Load arc", "Plane", "Pore boundaries"})
    EXPECT_NE(resolved.find(std::string("  set ") + entry), std::string::npos) << entry;
  r = run("run " + (out / "scene.resolved.prm").string() + " --output " + (out / "again").string() +
          " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = forcechain::Summary::from_json(read(out / "summary.json"));
  const auto again = forcechain::Summary::from_json(read(out / "again" / "summary.json"));
  EXPECT_EQ(again.number("lattice.nodes"), s.number("lattice.nodes"));
  EXPECT_EQ(again.number("fem.dofs"), s.number("fem.dofs"));
  fs::remove_all(out);
}

TEST(Calibration3D, PatchTestsGiveTheSixBySixStiffness) {
  // Stages = lattice, calibration in 3D: six strain states, calibration.stiffness_voigt 6 × 6
  // (xx, yy, zz, xy, yz, xz). Facet springs with α = 1 and the contour's rotations held: u = ε x
  // is exact, C = diag(E, E, E, E/2, E/2, E/2), ν = 0 (1e-10: solves to 1e-12). Free (the
  // default): the contour relaxes, softer (coupling/lattice_calibration.h), and E, ν are the
  // isotropic projection of the matrix written (K = C_iikk/9, μ from C_ijij; 1e-12, rounding).
  const fs::path out = fresh_dir("calibration-3d");
  const std::string scene = std::string(TEST_SCENES) + "/calibration-3d.prm";
  const std::string held = (out / "held.prm").string();
  fs::create_directories(out);
  std::ofstream(held) << read(scene)
                      << "subsection Calibration\n  set Contour rotations = held\nend\n";
  auto r = run("run " + held + " --output " + (out / "held").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto s = forcechain::Summary::from_json(read(out / "held" / "summary.json"));
  const double E = 1e9;
  EXPECT_EQ(s.text("calibration.contour_rotations"), "held");
  EXPECT_NEAR(s.number("calibration.youngs_modulus") / E, 1, 1e-10);
  EXPECT_NEAR(s.number("calibration.poisson_ratio"), 0, 1e-10);
  auto C = s.numbers("calibration.stiffness_voigt");
  ASSERT_EQ(C.size(), 36u);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(C[6 * i + j] / E, i != j ? 0 : i < 3 ? 1 : 0.5, 1e-10) << i << ", " << j;
  const auto held_diagonal = C;

  r = run("run " + scene + " --output " + (out / "free").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  s = forcechain::Summary::from_json(read(out / "free" / "summary.json"));
  EXPECT_EQ(s.text("calibration.contour_rotations"), "free");
  C = s.numbers("calibration.stiffness_voigt");
  ASSERT_EQ(C.size(), 36u);
  double c_iikk = 0, c_ijij = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c_iikk += C[6 * i + j];
    c_ijij += C[7 * i] + 2 * C[7 * (i + 3)];
    EXPECT_LT(C[7 * i], held_diagonal[7 * i]);
    EXPECT_LT(C[7 * (i + 3)], held_diagonal[7 * (i + 3)]);
  }
  const double K = c_iikk / 9, mu = (c_ijij - c_iikk / 3) / 10;
  EXPECT_NEAR(s.number("calibration.bulk_modulus") / K, 1, 1e-12);
  EXPECT_NEAR(s.number("calibration.shear_modulus") / mu, 1, 1e-12);
  EXPECT_NEAR(s.number("calibration.youngs_modulus") / (9 * K * mu / (3 * K + mu)), 1, 1e-12);
  EXPECT_NEAR(s.number("calibration.poisson_ratio"), (3 * K - 2 * mu) / (2 * (3 * K + mu)), 1e-12);
  EXPECT_GT(s.number("calibration.iterations"), 0);
  EXPECT_LT(s.number("calibration.max_relative_residual"), 1e-12);
  fs::remove_all(out);
}

TEST(Quickstart, The3DSceneRunsThroughEveryStage) {
  // A packing of deposited spheres, its lattice cut at the pores with cylindrical bridges,
  // solved on 6 DOF per node: the matrix fraction reached, the node stresses' mean equal to the
  // top reaction over its area (Love–Weber, to the solver's tolerance), a compressive top, every
  // node's Voronoi polyhedron in cells.vtu (the node volumes tile the solid).
  const fs::path out = fresh_dir("quickstart-3d");
  const auto r = run("run " + std::string(SHIPPED_SCENES) + "/quickstart-lem3d.prm --output " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"summary.json", "results.h5", "lattice.vtu", "cells.vtu", "particles.vtp", "contacts.vtp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto s = forcechain::Summary::from_json(read(out / "summary.json"));
  EXPECT_EQ(s.number("dim"), 3);
  EXPECT_EQ(s.number("lattice.dofs"), 6 * s.number("lattice.nodes"));
  EXPECT_NEAR(s.number("lattice.matrix_volume_fraction"), 0.10, 1e-3 * 0.10);  // its tolerance
  EXPECT_GT(s.number("lattice.contact_bonds"), 0);
  EXPECT_TRUE(s.boolean("lem.converged"));
  // CG to 1e-8: the unbalanced forces leave the identity at about that level.
  EXPECT_LT(s.number("lem.mean_vs_boundary_stress_error"), 1e-6);
  EXPECT_LT(s.number("lem.mean_stress.zz"), 0);
  EXPECT_GT(s.number("lem.contacts"), 0);
  fs::remove_all(out);
}

TEST(Quickstart, RunsAndItsStressesBalanceTheBoundaryReactions) {
  const fs::path out = fresh_dir("quickstart");
  const auto r = run("run " + std::string(SHIPPED_SCENES) + "/quickstart-lem2d.prm --output " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"summary.json", "scene.resolved.prm", "results.h5", "lattice.vtu",
                        "cells.vtu", "particles.vtp", "contacts.vtp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial");
  const auto s = forcechain::Summary::from_json(read(out / "summary.json"));
  EXPECT_EQ(s.number("dim"), 2);
  EXPECT_LT(s.number("lem.relative_residual"), 1e-8);
  EXPECT_GT(s.number("lattice.nodes"), 1000);
  // Σ_a V^a σ^a = Σ_a x_a ⊗ F_a^ext for any equilibrated lattice (physics.md §2 node stress), so
  // the box average of node stresses equals the top reaction over the top area to solver tolerance.
  EXPECT_LT(s.number("lem.mean_vs_boundary_stress_error"), 1e-6);
  // Compression: the top platen pushes down on the sample (Cauchy stress, tension positive).
  EXPECT_LT(s.number("lem.boundary_stress_yy"), 0);
  // The bridges reach the target matrix fraction (physics.md §2) on the exact geometry (the
  // bisection runs to 1e-12 of w, the area rule to ~1e-6); the conforming lattice's cells hold
  // it to their resolution: there is no closed form for that, and it scatters in sign with
  // the lattice (+3.4 % at 8 nodes per d_min here, −2.2 % at 12, −0.3 % at 24), so the band is
  // the size of the largest of those.
  const double target = s.number("lattice.target_matrix_volume_fraction");
  EXPECT_EQ(s.text("lattice.pore_boundaries"), "conforming");
  EXPECT_NEAR(s.number("lattice.exact_matrix_volume_fraction"), target, 1e-5 * target);
  EXPECT_NEAR(s.number("lattice.matrix_volume_fraction"), target, 0.04 * target);
  // The executable runs on the allocator it was built with (core/allocator.cpp): a link that
  // dropped jemalloc would fall back to glibc's malloc silently, and the runs would be slower.
  const std::string summary_text = read(out / "summary.json");
#ifdef FORCECHAIN_JEMALLOC
  EXPECT_NE(summary_text.find("\"allocator\": \"jemalloc 5."), std::string::npos) << summary_text;
#else
  EXPECT_NE(summary_text.find("\"allocator\": \"glibc malloc\""), std::string::npos)
      << summary_text;
#endif
  // The resolved scene runs again to the same figures.
  const fs::path again = fresh_dir("quickstart-again");
  ASSERT_EQ(run("run " + (out / "scene.resolved.prm").string() + " --output " + again.string() +
                " --quiet")
                .exit_code,
            0);
  const auto s2 = forcechain::Summary::from_json(read(again / "summary.json"));
  EXPECT_EQ(s2.number("lattice.nodes"), s.number("lattice.nodes"));
  EXPECT_NEAR(s2.number("lem.boundary_stress_yy"), s.number("lem.boundary_stress_yy"),
              1e-9 * std::abs(s.number("lem.boundary_stress_yy")));
  fs::remove_all(out);
  fs::remove_all(again);
}

TEST(Packing, SequentialDepositionOfSpheresRunsInThreeDimensions) {
  const fs::path out = fresh_dir("deposition-3d");
  const auto r = run("run " + std::string(TEST_SCENES) + "/deposition-3d.prm --output " +
                     out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = forcechain::Summary::from_json(read(out / "summary.json"));
  EXPECT_EQ(s.number("dim"), 3);
  EXPECT_EQ(s.text("packing.source"), "deposition");
  EXPECT_EQ(s.number("packing.particles"), 300);  // untrimmed: every sphere
  // Width = Depth = (N⟨V⟩/0.58)^(1/3) (core/packing_generation.h), with ⟨d³⟩ = 2 d_min² d_max² /
  // (d_min + d_max) for P(d) ∝ d⁻³ on [1, 2] mm: 8.97 mm.
  const double mean_d3 = 2 * 1e-6 * 4e-6 / 3e-3;
  const double side = std::cbrt(300 * M_PI / 6 * mean_d3 / 0.58);
  const auto box_max = s.numbers("packing.box_max");
  ASSERT_EQ(box_max.size(), 3u);
  EXPECT_NEAR(box_max[0], side, 1e-12 * side);
  EXPECT_NEAR(box_max[1], side, 1e-12 * side);  // the depth: z is the heap's height
  EXPECT_GT(box_max[2], side);                  // untrimmed: its highest top
  fs::remove_all(out);
}

TEST(Pipeline, ALatticeFromAnEarlierRunSolvesToTheSameStresses) {
  // design.md: a stage can take its input from an earlier run (set Input = DIR/results.h5).
  const fs::path base = fresh_dir("split");
  fs::create_directories(base);
  std::string scene = read(fs::path(TEST_SCENES) / "small-lem.prm");
  ASSERT_EQ(run("run " + std::string(TEST_SCENES) + "/small-lem.prm --quiet --output " +
                (base / "whole").string())
                .exit_code,
            0);
  const auto stages = scene.find("set Stages");
  scene.replace(stages, scene.find('\n', stages) - stages, "set Stages = packing, lattice, output");
  std::ofstream(base / "mesh.prm") << scene;
  std::ofstream(base / "solve.prm")
      << "set Stages = lem, output\nsubsection LEM\n  set Input = "
      << (base / "mesh" / "results.h5").string()
      << "\n  subsection Solver\n    set Tolerance = 1e-10\n  end\nend\n";
  ASSERT_EQ(
      run("run " + (base / "mesh.prm").string() + " --quiet --output " + (base / "mesh").string())
          .exit_code,
      0);
  const auto r = run("run " + (base / "solve.prm").string() + " --quiet --output " +
                     (base / "solve").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto whole = forcechain::Summary::from_json(read(base / "whole" / "summary.json"));
  const auto split = forcechain::Summary::from_json(read(base / "solve" / "summary.json"));
  EXPECT_EQ(split.number("lem.iterations"), whole.number("lem.iterations"));
  EXPECT_EQ(split.number("lem.contacts"), whole.number("lem.contacts"));
  EXPECT_NEAR(split.number("lem.elastic_energy"), whole.number("lem.elastic_energy"),
              1e-12 * whole.number("lem.elastic_energy"));
  fs::remove_all(base);
}

}  // namespace
