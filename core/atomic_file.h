#pragma once
// Files are written to a temporary name and renamed when complete (design.md), so a run
// that fails leaves nothing that looks finished.
#include <string>

namespace forcechain {

/// "<path>.partial": where a writer puts the data before commit_file renames it.
std::string partial_path(const std::string& path);
/// Renames partial_path(path) to path (atomic on one file system).
void commit_file(const std::string& path);
/// Writes `content` to path atomically.
void write_text_file_atomically(const std::string& path, const std::string& content);

}  // namespace forcechain
