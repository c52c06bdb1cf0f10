#pragma once
// Helpers for reading scene entries: lists, vectors and selections with
// messages that name the subsection and entry (style.md: parameters are checked where read).
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/vec.h"

namespace forcechain::app {

/// "subsection/entry" for messages, e.g. `lattice: "Matrix volume fraction"`.
std::string entry_name(const std::string& subsection, const std::string& entry);

/// Splits a comma-separated list, trimming blanks; empty items dropped.
std::vector<std::string> split_list(const std::string& text, char separator = ',');

/// A comma-separated vector of exactly dim numbers, e.g. "0, 0".
template <int dim>
Vec<dim> parse_vector(const std::string& text, const std::string& where);

/// `path` as given if absolute or empty, else relative to the scene's folder `scene_dir`.
std::string resolve_input_path(const std::string& path, const std::string& scene_dir);

/// Throws InputError("<where> = <value>: expected <expectation>") unless condition holds.
void require_entry(bool condition, const std::string& where, const std::string& value,
                   const std::string& expectation);

}  // namespace forcechain::app
