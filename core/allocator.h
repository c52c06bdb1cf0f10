#pragma once
// The memory allocator the executable was linked with (CMake option FORCECHAIN_JEMALLOC).
#include <string>

namespace forcechain {

/// "jemalloc 5.3.0 (transparent huge pages: always)" or "glibc malloc". Defined in
/// core/allocator.cpp, which is compiled into each executable (not into a library) because
/// jemalloc reads its compile-time configuration, `malloc_conf`, from the executable.
std::string allocator_description();

}  // namespace forcechain
