#include "core/memory.h"

#include <fstream>
#include <string>

namespace forcechain {
namespace {

double status_field_mib(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == field) {
      double kib = 0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(4096, '\n');
  }
  return 0;
}

}  // namespace

double peak_resident_mib() { return status_field_mib("VmHWM:"); }
double resident_mib() { return status_field_mib("VmRSS:"); }

}  // namespace forcechain
