#pragma once
// Running the forcechain command from a test: its exit code and stderr, a fresh output folder,
// a file's text. FORCECHAIN_BIN is the executable (set by tests/app/CMakeLists.txt).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace forcechain::test {

struct CommandResult {
  int exit_code;
  std::string err;
};

/// `prefix FORCECHAIN_BIN args`, stdout dropped, stderr kept.
inline CommandResult run_forcechain(const std::string& args, const std::string& prefix = "") {
  namespace fs = std::filesystem;
  const fs::path err =
      fs::temp_directory_path() / ("forcechain-test-" + std::to_string(::getpid()) + ".err");
  const std::string command =
      prefix + std::string(FORCECHAIN_BIN) + " " + args + " 2>" + err.string() + " >/dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

/// An empty temporary folder name for one test.
inline std::filesystem::path fresh_test_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("forcechain-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace forcechain::test
