#include "app/verify.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "app/verify_composite.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/summary.h"
#include "coupling/fem_verification.h"
#include "coupling/lem_verification.h"
#include "coupling/md_verification.h"

namespace forcechain::app {

namespace {

std::string report_markdown(const std::vector<coupling::VerificationCase>& cases, bool quick,
                            bool plots) {
  std::ostringstream md;
  md << "# forcechain verify" << (quick ? " --quick" : "") << "\n\n"
     << "Each case is a series over resolution (refinements of the mesh: h halves each time) or "
        "over the solver tolerance, with its error against a closed form and its run time "
        "(setup + assembly + solve, seconds on this machine).\n\n";
  if (plots) md << "![error against run time](error_vs_time.png)\n\n";
  for (const auto& c : cases) {
    md << "## " << c.name << "\n\n"
       << c.description << ". Error: " << c.error << "; second error: " << c.second_error
       << ".\n\n";
    md << "| " << c.parameter << " | h or dt | DOF | iterations (MD: steps) | error | "
       << "second error | s |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const auto& r : c.rows) {
      char line[256];
      std::snprintf(line, sizeof line, "| %g | %.4g | %lld | %d | %.3e | %.3e | %.3g |\n",
                    r.parameter, r.cell_size, r.dofs, r.iterations, r.error, r.stress_error,
                    r.seconds);
      md << line;
    }
    md << "\n";
    if (c.parameter != "tolerance") {
      char line[200];
      std::snprintf(line, sizeof line, "Observed rate (last two rows): %.2f", c.observed_rate);
      md << line;
      if (c.expected_rate > 0) md << " (expected " << c.expected_rate << ")";
      md << ". ";
    }
    char slope[120];
    std::snprintf(slope, sizeof slope, "Error ∝ time^%.2f over the series.\n\n", c.time_slope);
    md << slope;
  }
  return md.str();
}

}  // namespace

int run_verify(bool quick, const std::string& output_dir, bool quiet, MPI_Comm comm) {
  namespace fs = std::filesystem;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool root = rank == 0;
  if (root) {
    std::error_code error;
    fs::create_directories(output_dir, error);
    require_input(!error, "verify --output " + output_dir + ": cannot create the directory (" +
                              error.message() + ")");
  }
  const auto progress = [&](const std::string& line) {
    if (root && !quiet) std::fprintf(stderr, "[verify] %s\n", line.c_str());
  };
  auto cases = coupling::fem_verification_cases(quick, comm, progress);
  for (auto& c : coupling::lem_verification_cases(quick, comm, progress))
    cases.push_back(std::move(c));
  for (auto& c : coupling::md_verification_cases(quick, progress)) cases.push_back(std::move(c));
  if (!quick) cases.push_back(composite_verification_case(output_dir, comm, progress));
  if (!root) return 0;

  Summary summary;
  summary.set("quick", quick);
  std::vector<std::string> names;
  std::string failures;
  for (const auto& c : cases) {
    names.push_back(c.name);
    std::vector<double> parameter, h, dofs, errors, stress_errors, seconds, iterations;
    for (const auto& r : c.rows) {
      parameter.push_back(r.parameter);
      h.push_back(r.cell_size);
      dofs.push_back(static_cast<double>(r.dofs));
      errors.push_back(r.error);
      stress_errors.push_back(r.stress_error);
      seconds.push_back(r.seconds);
      iterations.push_back(r.iterations);
    }
    const std::string k = "cases." + c.name + ".";
    summary.set(k + "description", c.description);
    summary.set(k + "varied", c.parameter);
    summary.set(k + "error_measure", c.error);
    summary.set(k + c.parameter, parameter);
    summary.set(k + "cell_size", h);
    summary.set(k + "dofs", dofs);
    summary.set(k + "iterations", iterations);
    summary.set(k + "error", errors);
    summary.set(k + "second_error", stress_errors);
    summary.set(k + "second_error_measure", c.second_error);
    summary.set(k + "seconds", seconds);
    summary.set(k + "time_slope", c.time_slope);
    if (c.parameter != "tolerance") summary.set(k + "observed_rate", c.observed_rate);
    if (c.expected_rate > 0) {
      summary.set(k + "expected_rate", c.expected_rate);
      if (!(std::abs(c.observed_rate - c.expected_rate) <= 0.3))
        failures += c.name + " (observed rate " + figure(c.observed_rate, 3) + ", expected " +
                    figure(c.expected_rate, 2) + ") ";
    }
  }
  summary.set("cases_run", names);
  summary.set("passed", failures.empty());
  write_text_file_atomically(output_dir + "/summary.json", summary.to_json());

  // Plots by the project's Python script (matplotlib from Debian's python3); the report says
  // when they could not be made.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + std::string(FORCECHAIN_VERIFY_PLOT_SCRIPT) + "' '" +
                              output_dir + "' >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  const bool plots = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::string report = report_markdown(cases, quick, plots);
  if (!plots) report += "(No plots: " + python + " with matplotlib was not found.)\n";
  write_text_file_atomically(output_dir + "/report.md", report);
  if (!quiet)
    std::fprintf(stderr, "[verify] wrote %s (%zu cases)\n", output_dir.c_str(), cases.size());
  if (!failures.empty())
    throw NumericalError("verify: the series do not show their element's order: " + failures +
                         "(figures in " + output_dir + "/report.md)");
  return 0;
}

}  // namespace forcechain::app
