#pragma once
// One case of the stiff and extreme suite (scenes/verify/README.md): the shipped scene
// verify/<scene>.prm must converge with its iterations reported and its node stresses balancing
// the top reaction to 1e-4, the LEM's default Stress balance tolerance. Its summary goes to
// `summary` (a fatal failure if the run fails: check HasFatalFailure() before using it).
// SHIPPED_SCENES is the shipped scenes' folder (set by tests/app/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "command_runner.h"
#include "core/summary.h"

namespace forcechain::test {

inline void expect_converged_and_balanced(const std::string& scene, Summary& summary) {
  namespace fs = std::filesystem;
  const fs::path out = fresh_test_dir("extreme-" + scene);
  const auto r = run_forcechain("run " + std::string(SHIPPED_SCENES) + "/verify/" + scene +
                                ".prm --output " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  summary = Summary::from_json(read_text(out / "summary.json"));
  const Summary& s = summary;
  EXPECT_GE(s.number("lem.iterations"), 1);
  EXPECT_LE(s.number("lem.relative_residual"), s.number("lem.final_tolerance"));
  EXPECT_LT(s.number("lem.mean_vs_boundary_stress_error"), 1e-4);
  std::printf(
      "%s: %g iterations, relative residual %.2e (tolerance %.2e after %g re-solves), "
      "stress balance %.1e\n",
      scene.c_str(), s.number("lem.iterations"), s.number("lem.relative_residual"),
      s.number("lem.final_tolerance"), s.number("lem.stress_balance_resolves"),
      s.number("lem.mean_vs_boundary_stress_error"));
  fs::remove_all(out);
}

/// "matrix-0.001" → "matrix_0_001": a test name.
inline std::string test_name_of(std::string scene) {
  for (char& c : scene)
    if (c == '-' || c == '.') c = '_';
  return scene;
}

}  // namespace forcechain::test
