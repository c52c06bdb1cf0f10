#include "core/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace forcechain {

std::string partial_path(const std::string& path) { return path + ".partial"; }

void commit_file(const std::string& path) {
  if (std::rename(partial_path(path).c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + partial_path(path) + " to " + path);
}

void write_text_file_atomically(const std::string& path, const std::string& content) {
  {
    std::ofstream out(partial_path(path), std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + partial_path(path));
    out << content;
    if (!out) throw std::runtime_error("write to " + partial_path(path) + " failed");
  }
  commit_file(path);
}

}  // namespace forcechain
