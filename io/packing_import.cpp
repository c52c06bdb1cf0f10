#include "io/packing_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <vector>

#include "core/errors.h"

namespace forcechain::io {

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> tokens(const std::string& line) {
  std::string spaced = line;
  for (char& c : spaced)
    if (c == ',' || c == ';' || c == '\t') c = ' ';
  std::istringstream in(spaced);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

/// A whole-token number (std::stod would accept "1.5abc").
bool parse_number(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0' && errno != ERANGE;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::ifstream open_text(const std::string& path, const std::string& expected) {
  std::ifstream in(path);
  require_input(static_cast<bool>(in), path + ": cannot open the file (expected " + expected + ")");
  return in;
}

template <int dim>
std::string layout() {
  return dim == 2 ? "'x y r'" : "'x y z r'";
}

/// Column indices of a table, by name or by position.
template <int dim>
struct Columns {
  std::array<int, dim> coordinate{};
  int radius = dim;
  bool diameter = false;
  int id = -1, label = -1;
  std::size_t count = dim + 1;  // columns a data line must have (at least, with a header)
  bool named = false;
};

/// Columns from a header line of names, if it names at least the coordinates and the radius.
template <int dim>
std::optional<Columns<dim>> columns_from_header(const std::vector<std::string>& names) {
  static const char* axes[] = {"x", "y", "z"};
  Columns<dim> c;
  std::array<bool, dim> found{};
  bool radius = false;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string n = lower(names[k]);
    for (int a = 0; a < dim; ++a)
      if (n == axes[a]) c.coordinate[a] = static_cast<int>(k), found[a] = true;
    if (n == "r" || n == "radius")
      c.radius = static_cast<int>(k), radius = true, c.diameter = false;
    if (!radius && (n == "d" || n == "diameter"))
      c.radius = static_cast<int>(k), radius = true, c.diameter = true;
    if (n == "id") c.id = static_cast<int>(k);
    if (n == "label" || n == "type") c.label = static_cast<int>(k);
  }
  if (!radius || !std::all_of(found.begin(), found.end(), [](bool f) { return f; }))
    return std::nullopt;
  c.count = names.size();
  c.named = true;
  return c;
}

}  // namespace

template <int dim>
Packing<dim> read_packing_csv(const std::string& path, std::optional<Box<dim>> box) {
  std::ifstream in = open_text(path, "one particle per line " + layout<dim>());
  Columns<dim> columns;
  for (int a = 0; a < dim; ++a) columns.coordinate[a] = a;
  Packing<dim> packing;
  bool first = true;
  std::string raw;
  for (int line_number = 1; std::getline(in, raw); ++line_number) {
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const auto words = tokens(line);
    std::vector<double> numbers(words.size());
    bool numeric = true;
    for (std::size_t k = 0; k < words.size(); ++k)
      numeric = numeric && parse_number(words[k], numbers[k]);
    if (first) {
      first = false;
      const bool all_names = std::none_of(words.begin(), words.end(), [](const std::string& w) {
        double v;
        return parse_number(w, v);
      });
      if (all_names) {  // a header line
        if (auto named = columns_from_header<dim>(words)) columns = *named;
        continue;
      }
    }
    const bool count_ok =
        columns.named ? words.size() >= columns.count : words.size() == columns.count;
    if (!numeric || !count_ok)
      throw InputError(path + ":" + std::to_string(line_number) + ": expected " +
                       std::to_string(columns.count) + " numbers " +
                       (columns.named ? "(columns of the header)" : layout<dim>()) + ", found '" +
                       line + "'");
    Vec<dim> c;
    for (int a = 0; a < dim; ++a) c[a] = numbers[columns.coordinate[a]];
    double r = numbers[columns.radius];
    if (columns.diameter) r /= 2;
    packing.add(c, r);
    if (columns.id >= 0) packing.id.push_back(static_cast<int>(numbers[columns.id]));
    if (columns.label >= 0) packing.label.push_back(static_cast<int>(numbers[columns.label]));
  }
  require_input(packing.size() > 0,
                path + ": no particles found (expected one per line " + layout<dim>() + ")");
  if (box) {
    packing.box = *box;
  } else {
    Box<dim> bounds;
    bounds.min = Vec<dim>::Constant(std::numeric_limits<double>::infinity());
    bounds.max = Vec<dim>::Constant(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < packing.size(); ++i) {
      bounds.min = bounds.min.cwiseMin(packing.center[i] - Vec<dim>::Constant(packing.radius[i]));
      bounds.max = bounds.max.cwiseMax(packing.center[i] + Vec<dim>::Constant(packing.radius[i]));
    }
    packing.box = bounds;
  }
  validate_packing(packing, path);
  return packing;
}

Packing<3> read_lammps_dump(const std::string& path) {
  std::ifstream in = open_text(path, "a LAMMPS text dump");
  // Parse every frame, keep the last: a dump of a compaction run ends with the packed state.
  Packing<3> last;
  bool have_frame = false;
  Box<3> box;
  bool have_box = false;
  long long atoms = -1;
  std::string raw;
  int line_number = 0;
  auto where = [&] { return path + ":" + std::to_string(line_number); };
  auto next_line = [&](const std::string& what) {
    require_input(static_cast<bool>(std::getline(in, raw)),
                  where() + ": the file ends before " + what);
    ++line_number;
    return trim(raw);
  };
  while (std::getline(in, raw)) {
    ++line_number;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      const std::string count = next_line("the number of atoms");
      double v;
      require_input(parse_number(count, v) && v >= 0 && v == std::floor(v),
                    where() + ": expected the number of atoms, found '" + count + "'");
      atoms = static_cast<long long>(v);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      const auto flags = tokens(line.substr(std::string("ITEM: BOX BOUNDS").size()));
      require_input(
          std::none_of(flags.begin(), flags.end(),
                       [](const std::string& f) { return f == "xy" || f == "xz" || f == "yz"; }),
          where() + ": a triclinic box ('" + line + "'), expected an orthogonal one");
      for (int a = 0; a < 3; ++a) {
        const std::string bounds = next_line("the box bounds");
        const auto words = tokens(bounds);
        double lo, hi;
        require_input(
            words.size() == 2 && parse_number(words[0], lo) && parse_number(words[1], hi) &&
                lo < hi,
            where() + ": expected two numbers 'lo hi' with lo < hi, found '" + bounds + "'");
        box.min[a] = lo;
        box.max[a] = hi;
        box.periodic[a] = a < static_cast<int>(flags.size()) && flags[a] == "pp";
      }
      have_box = true;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      require_input(atoms >= 0, where() + ": ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      require_input(have_box, where() + ": ITEM: ATOMS before ITEM: BOX BOUNDS");
      const auto names = tokens(line.substr(std::string("ITEM: ATOMS").size()));
      std::map<std::string, int> column;
      for (std::size_t k = 0; k < names.size(); ++k) column[names[k]] = static_cast<int>(k);
      // Coordinates: plain, unwrapped or scaled, in that order of preference.
      std::array<int, 3> coordinate{};
      std::array<bool, 3> scaled{};
      static const char* axes[] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        const std::string x = axes[a];
        if (column.count(x))
          coordinate[a] = column[x];
        else if (column.count(x + "u"))
          coordinate[a] = column[x + "u"];
        else if (column.count(x + "s"))
          coordinate[a] = column[x + "s"], scaled[a] = true;
        else
          throw InputError(where() + ": no column " + x + ", " + x + "u or " + x + "s in '" + line +
                           "'");
      }
      int radius = -1;
      bool diameter = false;
      if (column.count("radius"))
        radius = column["radius"];
      else if (column.count("diameter"))
        radius = column["diameter"], diameter = true;
      require_input(radius >= 0, where() + ": no column radius or diameter in '" + line +
                                     "' (expected e.g. 'ITEM: ATOMS id type x y z radius')");
      const int id = column.count("id") ? column["id"] : -1;
      const int type = column.count("type") ? column["type"] : -1;

      Packing<3> frame;
      frame.box = box;
      for (long long k = 0; k < atoms; ++k) {
        const std::string atom = next_line("all " + std::to_string(atoms) + " atoms are read");
        const auto words = tokens(atom);
        std::vector<double> values(words.size());
        bool ok = words.size() == names.size();
        for (std::size_t w = 0; ok && w < words.size(); ++w) ok = parse_number(words[w], values[w]);
        require_input(ok, where() + ": expected " + std::to_string(names.size()) +
                              " numbers for the columns '" + trim(line.substr(11)) + "', found '" +
                              atom + "'");
        Vec<3> c;
        for (int a = 0; a < 3; ++a) {
          double x = values[coordinate[a]];
          if (scaled[a]) x = box.min[a] + x * (box.max[a] - box.min[a]);
          if (box.periodic[a]) {  // unwrapped images back into the cell
            const double l = box.max[a] - box.min[a];
            x = box.min[a] + (x - box.min[a]) - l * std::floor((x - box.min[a]) / l);
          }
          c[a] = x;
        }
        frame.add(c, diameter ? values[radius] / 2 : values[radius]);
        if (id >= 0) frame.id.push_back(static_cast<int>(values[id]));
        if (type >= 0) frame.label.push_back(static_cast<int>(values[type]));
      }
      if (!frame.id.empty()) {  // dumps are in no particular order unless dump_modify sort
        std::vector<std::size_t> order(frame.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(),
                  [&](auto a, auto b) { return frame.id[a] < frame.id[b]; });
        Packing<3> sorted;
        sorted.box = frame.box;
        for (auto i : order) {
          sorted.add(frame.center[i], frame.radius[i]);
          sorted.id.push_back(frame.id[i]);
          if (!frame.label.empty()) sorted.label.push_back(frame.label[i]);
        }
        frame = std::move(sorted);
      }
      last = std::move(frame);
      have_frame = true;
    }
  }
  require_input(have_frame, path + ": no 'ITEM: ATOMS' section (expected a LAMMPS text dump)");
  validate_packing(last, path);
  return last;
}

template Packing<2> read_packing_csv<2>(const std::string&, std::optional<Box<2>>);
template Packing<3> read_packing_csv<3>(const std::string&, std::optional<Box<3>>);

}  // namespace forcechain::io
