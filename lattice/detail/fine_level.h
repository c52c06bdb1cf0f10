#pragma once
// The finest level of the LEM solve on node blocks (private to lattice/: included by
// lattice/trilinos_solve.cpp, lattice/fine_level.cpp and their tests only).
#include <Teuchos_ParameterList.hpp>
#include <Teuchos_RCP.hpp>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_Operator.hpp>

#include <string>

namespace forcechain::lattice {
class NodeBlockMatrix;
}

namespace forcechain::lattice::detail {

using FineMatrix = Tpetra::CrsMatrix<double>;
using FineOperator = Tpetra::Operator<double>;

/// y = A x with A stored by node blocks of dofs_per_node × dofs_per_node (3 in 2D, 6 in 3D:
/// lattice/node_block_matrix.h): the same product as A->apply, to rounding. Null if
/// NodeBlockMatrix has no kernels for dofs_per_node, if A's rows are not whole nodes on every
/// rank, or A is not symmetric (NodeBlockMatrix stores one triangle).
/// The operator copies A's values: a later change of A does not reach it.
Teuchos::RCP<FineOperator> make_node_block_operator(const Teuchos::RCP<const FineMatrix>& A,
                                                    int dofs_per_node);

/// The V-cycle of `muelu` (a MueLu::TpetraOperator from create_muelu_preconditioner) with its
/// finest level — the Chebyshev pre- and post-smoothing and the residual, which were two
/// thirds of a CG iteration at 2.56M DOF — done on the node blocks of `blocks` (from
/// make_node_block_operator on the same matrix). The coarser levels stay MueLu's. The same
/// preconditioner as `muelu` to rounding: the smoother's degree, eigenvalue ratio, boost and
/// λ_max are read from MueLu's level-0 Ifpack2 Chebyshev. `muelu_parameters` is the list the
/// hierarchy was built from. Returns null, with the reason in `why_not`, where MueLu's level
/// 0 is not one this reproduces (another smoother, a W-cycle, a rebalanced or explicit
/// restriction, one level only); the caller then uses `muelu` itself.
Teuchos::RCP<FineOperator> make_node_block_vcycle(const Teuchos::RCP<FineOperator>& muelu,
                                                  const Teuchos::RCP<FineOperator>& blocks,
                                                  const Teuchos::ParameterList& muelu_parameters,
                                                  std::string& why_not);

/// The node blocks of an operator from make_node_block_operator (null for another operator).
const NodeBlockMatrix* node_block_matrix(const Teuchos::RCP<FineOperator>& blocks);

/// After make_node_block_vcycle has replaced `muelu`'s finest level: releases what MueLu keeps
/// on level 0 — its matrix, its smoothers (which hold the matrix too) and its near-nullspace
/// and coordinates — which the V-cycle on node blocks never reads (it iterates MueLu's
/// hierarchy from level 1, and Hierarchy::Iterate reads only the levels from its start). The
/// caller can then free the scalar CSR matrix, the largest array of the solve (79 entries of
/// 12 bytes a row in 3D against the blocks' 49 bytes).
void release_muelu_fine_level(const Teuchos::RCP<FineOperator>& muelu);

}  // namespace forcechain::lattice::detail
