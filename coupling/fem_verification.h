#pragma once
// The continuum model's verification problems (tests/coupling and `forcechain verify`), and
// their series over resolution and solver tolerance: error against run time.
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "coupling/closed_forms.h"
#include "coupling/fem_elasticity.h"

namespace forcechain::coupling {

/// The manufactured solution on the unit square (Dirichlet all round, its body force).
FemProblem<2> manufactured_problem(const closed_form::Manufactured& m, FemCellShape shape,
                                   int degree, int refinements);

/// Kirsch's field on the square plate [−L, L]² with a hole of radius a: the exact tractions on
/// the plate's faces, statically determinate supports.
FemProblem<2> kirsch_problem(FemCellShape shape, int degree, int refinements, double S, double a,
                             double L);

/// The Brazilian disk of radius R, thickness t, loaded by P through a radial pressure
/// p0 cos²(πφ/2α) within α of the vertical at both poles (Q elements).
FemProblem<2> brazilian_problem(int degree, int refinements, double R, double t, double P,
                                double alpha);

/// One verification run: what was varied, its size, its error and its time.
struct VerificationRow {
  double parameter = 0;  // refinements or solver tolerance
  double cell_size = 0;  // h [m]: the coarse cell edge / 2^refinements
  long long dofs = 0;
  int iterations = 0;
  double error = 0;         // the case's error measure (relative)
  double stress_error = 0;  // the case's second measure (VerificationCase::second_error), or 0
  double seconds = 0;       // setup + assemble + solve
};

struct VerificationCase {
  std::string name;         // e.g. "fem-manufactured-q2"
  std::string description;  // one line: problem, element, what is varied
  std::string parameter;    // "refinements" or "tolerance"
  std::string error;        // what `error` measures
  std::string second_error = "relative L2 error of σ";  // what `stress_error` measures
  std::vector<VerificationRow> rows;
  double observed_rate = 0;  // −d log e / d log h over the last two rows (resolution series)
  double expected_rate = 0;  // from the element's order (0: none, e.g. a tolerance series)
  double time_slope = 0;     // least-squares d log e / d log t over the rows
};

/// Sets a case's observed rate (−d log e / d log h, or dt, over its last two rows; not for a
/// tolerance series) and its error-against-time slope (least squares over the rows).
void finish_case(VerificationCase& c);

/// The FEM cases; quick: the small subset for CI. `progress` gets a line per run.
std::vector<VerificationCase> fem_verification_cases(
    bool quick, MPI_Comm comm, const std::function<void(const std::string&)>& progress);

}  // namespace forcechain::coupling
