#pragma once
// The MueLu preconditioner of the LEM solve (private to lattice/: included by
// lattice/trilinos_solve.cpp and lattice/muelu_preconditioner.cpp only).
#include <Teuchos_ParameterList.hpp>
#include <Teuchos_RCP.hpp>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_Operator.hpp>

namespace forcechain::lattice::detail {

using MueLuMatrix = Tpetra::CrsMatrix<double>;
using MueLuOperator = Tpetra::Operator<double>;

/// MueLu::CreateTpetraPreconditioner, step by step, so that on every level whose aggregation
/// uses MueLu 13.2's blocked "classical" dropping (several DOFs per node, a drop tolerance),
/// the amalgamation and the strength-of-connection graph come from the factories of
/// muelu_preconditioner.cpp instead: the same graph, from the local CSR arrays. MueLu's own
/// (a std::map per DOF, a virtual row view per DOF row) took 2.3 s of a 6 s hierarchy at
/// 2.56M DOF. `reference_graph` keeps MueLu's factories (to check ours against them).
/// `parameters` is MueLu's list, with the "user data" sublist (Nullspace, Coordinates) as
/// CreateTpetraPreconditioner takes it. `levels_rewired`: the levels whose graph is ours.
Teuchos::RCP<MueLuOperator> create_muelu_preconditioner(const Teuchos::RCP<MueLuMatrix>& A,
                                                        Teuchos::ParameterList& parameters,
                                                        bool reference_graph, int& levels_rewired);

}  // namespace forcechain::lattice::detail
