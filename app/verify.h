#pragma once
// `forcechain verify [--quick] [--output DIR]`: the verification cases, each a series over
// resolution or solver tolerance with its error and run time (design.md), written as
// DIR/summary.json, DIR/report.md and DIR/*.png.
#include <mpi.h>

#include <string>

namespace forcechain::app {

/// Runs the cases; 0 when every resolution series shows its element's order (within 0.3),
/// else NumericalError naming the case and its figures (exit 3).
int run_verify(bool quick, const std::string& output_dir, bool quiet, MPI_Comm comm);

}  // namespace forcechain::app
