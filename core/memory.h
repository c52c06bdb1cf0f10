#pragma once
// The process's resident memory, for the peak-memory figures of summary.json ("memory.*") and
// the benches: read from /proc/self/status (Linux); 0 where that is not available.
namespace forcechain {

/// VmHWM: the largest resident set of the process so far [MiB].
double peak_resident_mib();
/// VmRSS: the resident set now [MiB].
double resident_mib();

}  // namespace forcechain
