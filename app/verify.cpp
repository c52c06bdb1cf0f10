#include "app/verify.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "app/verify_composite.h"
#include "app/verify_distributions.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/summary.h"
#include "coupling/fem_verification.h"
#include "coupling/lem_verification.h"
#include "coupling/md_verification.h"

namespace forcechain::app {

namespace {

std::string number(double value, const char* format = "%.3e") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The names of a case's further row figures, in their first order of appearance.
std::vector<std::string> figure_names(const coupling::VerificationCase& c) {
  std::vector<std::string> names;
  for (const auto& r : c.rows)
    for (const auto& [name, value] : r.figures)
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

double row_figure(const coupling::VerificationRow& r, const std::string& name) {
  for (const auto& [key, value] : r.figures)
    if (key == name) return value;
  return std::nan("");
}

std::string report_markdown(const std::vector<coupling::VerificationCase>& cases, bool quick,
                            bool plots, const std::string& fault) {
  std::size_t failed = 0;
  for (const auto& c : cases) failed += c.passed() ? 0 : 1;
  std::ostringstream md;
  md << "# forcechain verify" << (quick ? " --quick" : "")
     << (fault.empty() ? "" : " --fault " + fault) << "\n\n"
     << "Each case is a series over resolution (refinements of the mesh: h halves each time, or "
        "the lattice's bond length), time step or solver tolerance, with its error against a "
        "closed form (or an independent reference) and its run time (setup + assembly + solve, "
        "seconds on this machine), and the criterion it must meet.\n\n"
     << "**" << cases.size() - failed << " of " << cases.size() << " cases passed"
     << (failed ? "; FAILED:" : ".");
  for (const auto& c : cases)
    if (!c.passed()) md << " " << c.name;
  md << "**\n\n";
  if (!fault.empty())
    md << "A fault was put into the cases on purpose (`--fault " << fault
       << "`): the cases it breaks must fail. The LEM cases, which no fault reaches, were not "
          "run.\n\n";
  if (plots) md << "![error against run time](error_vs_time.png)\n\n";
  for (const auto& c : cases) {
    md << "## " << c.name << (c.passed() ? " — passed" : " — FAILED") << "\n\n"
       << c.description << ". Error: " << c.error << "; second error: " << c.second_error << ".\n\n"
       << "Criterion: " << c.criterion << ".\n\n";
    if (!c.passed()) {
      md << "Failed:";
      for (const auto& f : c.failures) md << " " << f << ";";
      md << "\n\n";
    }
    const bool variants = !c.rows.empty() && !c.rows.front().variant.empty();
    const auto extra = figure_names(c);
    md << "| " << (variants ? "variant | " : "") << c.parameter
       << " | h or dt | DOF | iterations (MD: steps) | error | second error |";
    for (const auto& name : extra) md << " " << name << " |";
    md << " s |\n|" << (variants ? "---|" : "") << "---|---|---|---|---|---|";
    for (std::size_t k = 0; k < extra.size(); ++k) md << "---|";
    md << "---|\n";
    for (const auto& r : c.rows) {
      md << "| " << (variants ? r.variant + " | " : "") << number(r.parameter, "%g") << " | "
         << number(r.cell_size, "%.4g") << " | " << r.dofs << " | " << r.iterations << " | "
         << number(r.error) << " | " << number(r.stress_error) << " |";
      for (const auto& name : extra) md << " " << number(row_figure(r, name), "%.4g") << " |";
      md << " " << number(r.seconds, "%.3g") << " |\n";
    }
    md << "\n";
    if (c.parameter != "tolerance" && !variants) {
      md << "Observed rate (last two rows): " << number(c.observed_rate, "%.2f")
         << "; least squares over the rows: " << number(c.least_squares_rate, "%.2f");
      if (c.expected_rate > 0) md << " (theory: " << number(c.expected_rate, "%g") << ")";
      md << ". ";
    }
    for (const auto& [name, value] : c.figures) md << name << " " << number(value, "%.3g") << ". ";
    md << "Error ∝ time^" << number(c.time_slope, "%.2f") << " over the series.\n\n";
  }
  return md.str();
}

void record_case(Summary& summary, const coupling::VerificationCase& c) {
  std::vector<double> parameter, h, dofs, errors, stress_errors, seconds, iterations;
  std::vector<std::string> variants;
  for (const auto& r : c.rows) {
    parameter.push_back(r.parameter);
    h.push_back(r.cell_size);
    dofs.push_back(static_cast<double>(r.dofs));
    errors.push_back(r.error);
    stress_errors.push_back(r.stress_error);
    seconds.push_back(r.seconds);
    iterations.push_back(r.iterations);
    variants.push_back(r.variant);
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
  if (!c.rows.empty() && !c.rows.front().variant.empty()) summary.set(k + "variant", variants);
  for (const auto& name : figure_names(c)) {
    std::vector<double> values;
    for (const auto& r : c.rows) values.push_back(row_figure(r, name));
    summary.set(k + name, values);
  }
  for (const auto& [name, value] : c.figures) summary.set(k + name, value);
  if (c.parameter != "tolerance") {
    summary.set(k + "observed_rate", c.observed_rate);
    summary.set(k + "least_squares_rate", c.least_squares_rate);
  }
  if (c.expected_rate > 0) summary.set(k + "expected_rate", c.expected_rate);
  summary.set(k + "criterion", c.criterion);
  summary.set(k + "passed", c.passed());
  summary.set(k + "failures", c.failures);
}

}  // namespace

int run_verify(const VerifyOptions& options, MPI_Comm comm) {
  namespace fs = std::filesystem;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool root = rank == 0;
  const auto faults = options.fault.empty() ? coupling::VerificationFaults{}
                                            : coupling::verification_fault(options.fault);
  if (root) {
    std::error_code error;
    fs::create_directories(options.output_dir, error);
    require_input(!error, "verify --output " + options.output_dir +
                              ": cannot create the directory (" + error.message() + ")");
  }
  const auto progress = [&](const std::string& line) {
    if (root && !options.quiet) std::fprintf(stderr, "[verify] %s\n", line.c_str());
  };
  const bool quick = options.quick;
  auto cases = coupling::fem_verification_cases(quick, comm, progress, faults);
  // No fault reaches the LEM cases: with one, they are not run (they are most of the quick
  // suite's time, and a fault run is there to show the cases it breaks fail).
  if (options.fault.empty())
    for (auto& c : coupling::lem_verification_cases(quick, comm, progress))
      cases.push_back(std::move(c));
  for (auto& c : coupling::md_verification_cases(quick, progress, faults))
    cases.push_back(std::move(c));
  if (!quick) {
    cases.push_back(composite_verification_case(options.output_dir, comm, progress));
    cases.push_back(distribution_resolution_case(options.output_dir, comm, progress));
  }
  if (!root) return 0;

  Summary summary;
  summary.set("quick", quick);
  if (!options.fault.empty()) summary.set("fault", options.fault);
  std::vector<std::string> names, failed;
  for (const auto& c : cases) {
    names.push_back(c.name);
    if (!c.passed()) failed.push_back(c.name);
    record_case(summary, c);
  }
  summary.set("cases_run", names);
  summary.set("cases_failed", failed);
  summary.set("passed", failed.empty());
  write_text_file_atomically(options.output_dir + "/summary.json", summary.to_json());

  // Plots by the project's Python script (matplotlib from Debian's python3); the report says
  // when they could not be made.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + std::string(FORCECHAIN_VERIFY_PLOT_SCRIPT) + "' '" +
                              options.output_dir + "' >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  const bool plots = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::string report = report_markdown(cases, quick, plots, options.fault);
  if (!plots) report += "(No plots: " + python + " with matplotlib was not found.)\n";
  write_text_file_atomically(options.output_dir + "/report.md", report);
  if (!options.quiet)
    std::fprintf(stderr, "[verify] wrote %s (%zu cases, %zu failed)\n", options.output_dir.c_str(),
                 cases.size(), failed.size());
  if (!failed.empty()) {
    std::string what;
    for (const auto& c : cases)
      if (!c.passed()) what += "\n  " + c.name + ": " + c.failures.front();
    throw NumericalError("verify: " + std::to_string(failed.size()) + " of " +
                         std::to_string(cases.size()) + " cases failed their criterion (" +
                         options.output_dir + "/report.md):" + what);
  }
  return 0;
}

}  // namespace forcechain::app
