#include "app/parameters.h"

#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace forcechain::app {

std::string entry_name(const std::string& subsection, const std::string& entry) {
  return subsection + ": \"" + entry + "\"";
}

std::vector<std::string> split_list(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) {
    const auto first = item.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const auto last = item.find_last_not_of(" \t");
    items.push_back(item.substr(first, last - first + 1));
  }
  return items;
}

template <int dim>
Vec<dim> parse_vector(const std::string& text, const std::string& where) {
  const auto items = split_list(text);
  require_entry(items.size() == dim, where, text, std::to_string(dim) + " comma-separated numbers");
  Vec<dim> v;
  for (int d = 0; d < dim; ++d) {
    try {
      std::size_t used = 0;
      v[d] = std::stod(items[d], &used);
      require_entry(used == items[d].size(), where, text, "numbers");
    } catch (const std::logic_error&) {
      require_entry(false, where, text, std::to_string(dim) + " comma-separated numbers");
    }
  }
  return v;
}

std::string resolve_input_path(const std::string& path, const std::string& scene_dir) {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  return (p.is_absolute() ? p : std::filesystem::absolute(std::filesystem::path(scene_dir) / p))
      .lexically_normal()
      .string();
}

void require_entry(bool condition, const std::string& where, const std::string& value,
                   const std::string& expectation) {
  if (!condition) throw InputError(where + " = " + value + ": expected " + expectation);
}

template Vec<2> parse_vector<2>(const std::string&, const std::string&);
template Vec<3> parse_vector<3>(const std::string&, const std::string&);

}  // namespace forcechain::app
