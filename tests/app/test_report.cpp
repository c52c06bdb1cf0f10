// `forcechain report RUN_DIR` on a finished small run (issue: the report): exit 0, report.md
// written, every PNG it links exists and is a valid PNG, every numeric figure of summary.json
// is in its table (key in backticks, value to the 6 significant digits the report prints), a
// failed fit is named with its reason and not drawn, the fabric rose is there; and a folder
// without summary.json is exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int exit_code(const std::string& command) {
  const int status = std::system(command.c_str());
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every leaf of summary.json under its dotted key (arrays are leaves).
void leaves(const nlohmann::json& node, const std::string& key,
            std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (node.is_object()) {
    for (const auto& [k, v] : node.items()) leaves(v, key.empty() ? k : key + "." + k, out);
  } else {
    out.emplace_back(key, node);
  }
}

// The value cell of each row `| \`key\` | value | unit |` of report.md, by key.
std::map<std::string, std::string> table_rows(const std::string& markdown) {
  std::map<std::string, std::string> rows;
  const std::regex row(R"(^\| `([^`]+)` \| (.*) \| ([^|]*) \|$)");
  std::istringstream lines(markdown);
  std::string line;
  std::smatch m;
  while (std::getline(lines, line))
    if (std::regex_match(line, m, row)) rows[m[1]] = m[2];
  return rows;
}

// The comma-separated numbers of a table cell.
std::vector<double> numbers_of(const std::string& cell) {
  std::vector<double> out;
  std::stringstream parts(cell);
  std::string part;
  while (std::getline(parts, part, ',')) out.push_back(std::stod(part));
  return out;
}

}  // namespace

TEST(Report, WritesPlotsAndEveryFigureOfTheRun) {
  const fs::path out =
      fs::temp_directory_path() / ("forcechain-report-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string bin = FORCECHAIN_BIN;
  // The issue asks for the report of the quickstart run itself.
  ASSERT_EQ(exit_code(bin + " run " + SHIPPED_SCENES + "/quickstart-lem2d.prm --quiet --output " +
                      out.string()),
            0);
  ASSERT_EQ(exit_code(bin + " report " + out.string()), 0);
  ASSERT_TRUE(fs::is_regular_file(out / "report.md"));
  const std::string markdown = read_all(out / "report.md");

  // Every linked PNG exists, starts with the PNG signature and is more than a stub.
  const std::regex image(R"(!\[[^\]]*\]\(([^)]+\.png)\))");
  std::size_t images = 0;
  for (std::sregex_iterator it(markdown.begin(), markdown.end(), image), end; it != end; ++it) {
    const fs::path png = out / (*it)[1].str();
    SCOPED_TRACE(png.string());
    ++images;
    ASSERT_TRUE(fs::is_regular_file(png));
    EXPECT_GT(fs::file_size(png), 2000u);
    const std::string head = read_all(png).substr(0, 8);
    EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8));
  }
  // The run has the analysis stage: force PDFs, network, node stresses, pressure phases.
  EXPECT_GE(images, 8u);
  for (const auto& entry : fs::directory_iterator(out))  // no temporary left behind
    EXPECT_EQ(entry.path().extension().string().find("tmp"), std::string::npos) << entry.path();

  // Every numeric figure of summary.json is in the table, to the printed precision.
  const auto summary = nlohmann::json::parse(read_all(out / "summary.json"));
  std::vector<std::pair<std::string, nlohmann::json>> figures;
  leaves(summary, "", figures);
  const auto rows = table_rows(markdown);
  std::size_t numeric = 0;
  for (const auto& [key, value] : figures) {
    SCOPED_TRACE(key);
    std::vector<double> expected;
    if (value.is_number()) expected.push_back(value.get<double>());
    if (value.is_array() && !value.empty() && value[0].is_number())
      for (const auto& v : value) expected.push_back(v.get<double>());
    const auto row = rows.find(key);
    ASSERT_NE(row, rows.end()) << "no table row for " << key;
    if (expected.empty()) continue;
    ++numeric;
    const auto shown = numbers_of(row->second);
    ASSERT_EQ(shown.size(), expected.size()) << row->second;
    for (std::size_t k = 0; k < shown.size(); ++k)
      EXPECT_NEAR(shown[k], expected[k], 1e-5 * std::abs(expected[k])) << row->second;
  }
  EXPECT_GT(numeric, 50u);

  // A fit outside its physical range is reported as failed and not drawn (analysis::check_fit).
  // On the quickstart's 143 compressive contacts the alternative form's three parameters trade
  // off: its β is not resolved (0.38 ± 1.18).
  const auto& fits = summary["analysis"]["lem"]["normal_force"];
  const auto& alternative = fits["alternative_form_nlls"];
  ASSERT_TRUE(alternative["failed"].get<bool>()) << alternative.dump();
  const std::string reason = alternative["reason"].get<std::string>();
  EXPECT_NE(reason.find("beta = "), std::string::npos) << reason;
  EXPECT_NE(reason.find("expected beta >"), std::string::npos) << reason;
  EXPECT_FALSE(alternative.contains("beta"));  // no parameter reported as if valid
  // The report names it with its reason and draws only the others.
  std::size_t valid = 0;
  for (const auto& [name, fit] : fits.items())
    if (fit.is_object() && fit.contains("failed") && !fit["failed"].get<bool>()) ++valid;
  ASSERT_GE(valid, 1u);
  EXPECT_NE(markdown.find("fit failed: " + reason), std::string::npos);
  EXPECT_NE(markdown.find("; " + std::to_string(valid) + " fits drawn"), std::string::npos);
  // The fabric of the network: its figures and its rose.
  const auto& fabric = summary["analysis"]["lem"]["fabric"];
  for (const char* key : {"contacts", "a_c", "a_n", "a_t", "stress_ratio", "stress_ratio_estimate",
                          "relative_difference"})
    EXPECT_TRUE(fabric.contains(key)) << key;
  EXPECT_NE(markdown.find("![lem fabric and force anisotropy](fabric_lem.png)"), std::string::npos);
  fs::remove_all(out);
}

TEST(Report, The3DStressMapIsTheCellsCutByThePlane) {
  // In 3D the maps are drawn on the sections of the Voronoi polyhedra by Report/Cut plane: on a
  // lattice of the whole box they tile the plane's section of the box exactly (the caption
  // states the fraction covered), here through a plane where faces of cells lie (y = 0.5 on a
  // box whose edge points are symmetric about it), each counted once.
  const fs::path out =
      fs::temp_directory_path() / ("forcechain-report-3d-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  const fs::path scene = out / "box3d.prm";
  std::ofstream(scene) << "set Dimension = 3\nset Stages = lattice, lem, output\n"
                          "subsection Lattice\n  set Domain = box\n  set Bond length = 0.15\n"
                          "end\nsubsection LEM\n  set Element = facet spring\nend\n"
                          "subsection Report\n  set Cut plane = y = 0.5\nend\n";
  const std::string bin = FORCECHAIN_BIN;
  ASSERT_EQ(exit_code(bin + " run " + scene.string() + " --quiet --output " + out.string()), 0);
  ASSERT_EQ(exit_code(bin + " report " + out.string()), 0);
  const std::string markdown = read_all(out / "report.md");
  const std::regex caption(R"(by the plane y = 0.5 m \((\d+) cells covering ([0-9.]+) of the box)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(markdown, m, caption)) << markdown.substr(0, 2000);
  EXPECT_GT(std::stoi(m[1]), 50);
  EXPECT_NEAR(std::stod(m[2]), 1.0, 1e-6);  // printed to 6 decimals
  EXPECT_TRUE(fs::is_regular_file(out / "node_stress_map.png"));
  fs::remove_all(out);
}

TEST(Report, FolderWithoutSummaryIsBadInput) {
  const fs::path out =
      fs::temp_directory_path() / ("forcechain-report-empty-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  EXPECT_EQ(exit_code(std::string(FORCECHAIN_BIN) + " report " + out.string() + " 2>/dev/null"), 2);
  // The script itself, as well as the command's own check, says so with exit 2.
  EXPECT_EQ(exit_code("/usr/bin/python3 " + std::string(REPORT_SCRIPT) + " " + out.string() +
                      " 2>/dev/null"),
            2);
  EXPECT_FALSE(fs::exists(out / "report.md"));
  fs::remove_all(out);
}
