// The executables' allocator. Linked into forcechain and the Poisson baseline only (see
// forcechain_use_allocator in CMakeLists.txt), so that both run on the same allocator.
//
// Why jemalloc on transparent huge pages: on the project's VM a first touch of a 4 KiB page
// costs several microseconds (a hypervisor exit), and the LEM setup allocates the multigrid
// products afresh (~1 GB each at 2.5M DOF). Measured at 2.3M DOF (4384-particle reference
// sample, one core, bench/README.md): the run 42.7 s with glibc's malloc, 32.0 s with this
// configuration (setup 13.4 -> 9.4 s, assembly 5.0 -> 2.7 s, solve 17.6 -> 13.9 s).
#include "core/allocator.h"

#ifdef FORCECHAIN_JEMALLOC
#include <jemalloc/jemalloc.h>

#include <cstddef>

// jemalloc reads this at its initialisation; the environment (MALLOC_CONF) still overrides
// it. "thp:always" madvises jemalloc's memory for huge pages (a no-op where the kernel's
// transparent_hugepage mode is "never"); metadata likewise once it grows.
extern "C" {
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
#endif

namespace forcechain {

std::string allocator_description() {
#ifdef FORCECHAIN_JEMALLOC
  const char* version = nullptr;
  std::size_t size = sizeof(version);
  if (mallctl("version", &version, &size, nullptr, 0) != 0 || !version) version = "?";
  const char* thp = nullptr;
  size = sizeof(thp);
  if (mallctl("opt.thp", &thp, &size, nullptr, 0) != 0 || !thp) thp = "?";
  std::string v(version);
  // "5.3.0-0-g54eaed1d8b56b1aa528be3bdd1877e59c56fa90c": the release is enough.
  if (const auto dash = v.find('-'); dash != std::string::npos) v.resize(dash);
  return "jemalloc " + v + " (transparent huge pages: " + thp + ")";
#else
  return "glibc malloc";
#endif
}

}  // namespace forcechain
