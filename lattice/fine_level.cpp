// The finest level of the LEM solve on node blocks: see lattice/detail/fine_level.h.
#include "lattice/detail/fine_level.h"

#include <Ifpack2_Chebyshev.hpp>
#include <MueLu_Hierarchy.hpp>
#include <MueLu_Ifpack2Smoother.hpp>
#include <MueLu_Level.hpp>
#include <MueLu_TpetraOperator.hpp>
#include <MueLu_TrilinosSmoother.hpp>
#include <Teuchos_DefaultMpiComm.hpp>
#include <Tpetra_Import.hpp>
#include <Tpetra_MultiVector.hpp>
#include <Xpetra_MultiVectorFactory.hpp>
#include <Xpetra_TpetraMultiVector.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "lattice/node_block_matrix.h"

namespace forcechain::lattice::detail {
namespace {

using Teuchos::RCP;
using Teuchos::rcp;
using SC = double;
using LO = FineMatrix::local_ordinal_type;
using GO = FineMatrix::global_ordinal_type;
using NO = FineMatrix::node_type;
using Map = Tpetra::Map<LO, GO, NO>;
using MV = Tpetra::MultiVector<SC, LO, GO, NO>;
using Import = Tpetra::Import<LO, GO, NO>;
using XMV = Xpetra::MultiVector<SC, LO, GO, NO>;
using XTMV = Xpetra::TpetraMultiVector<SC, LO, GO, NO>;
using XOperator = Xpetra::Operator<SC, LO, GO, NO>;
using XImport = Xpetra::Import<LO, GO, NO>;
using Hierarchy = MueLu::Hierarchy<SC, LO, GO, NO>;
using SmootherBase = MueLu::SmootherBase<SC, LO, GO, NO>;
using Ifpack2Smoother = MueLu::Ifpack2Smoother<SC, LO, GO, NO>;
using TrilinosSmoother = MueLu::TrilinosSmoother<SC, LO, GO, NO>;
using Chebyshev = Ifpack2::Chebyshev<Tpetra::RowMatrix<SC, LO, GO, NO>>;

/// y = A x on node blocks; x's ghost entries imported through A's own importer.
class NodeBlockOperator : public FineOperator {
 public:
  NodeBlockOperator(const RCP<const FineMatrix>& A, std::shared_ptr<const NodeBlockMatrix> K)
      : A_map_(A->getRowMap()),
        column_map_(A->getColMap()),
        importer_(A->getGraph()->getImporter()),
        K_(std::move(K)) {
    if (!importer_.is_null()) columns_ = rcp(new MV(column_map_, 1));
  }

  RCP<const Map> getDomainMap() const override { return A_map_; }
  RCP<const Map> getRangeMap() const override { return A_map_; }
  bool hasTransposeApply() const override { return true; }  // symmetric

  void apply(const MV& X, MV& Y, Teuchos::ETransp mode = Teuchos::NO_TRANS,
             SC alpha = Teuchos::ScalarTraits<SC>::one(),
             SC beta = Teuchos::ScalarTraits<SC>::zero()) const override {
    for (std::size_t j = 0; j < X.getNumVectors(); ++j) {
      const double* x = with_ghosts(*X.getVector(j));
      auto y = Y.getDataNonConst(j);
      if (alpha == 1 && beta == 0) {
        K_->multiply(x, y.getRawPtr());
      } else {
        product_.resize(K_->rows());
        K_->multiply(x, product_.data());
        for (std::size_t i = 0; i < K_->rows(); ++i)
          y[i] = alpha * product_[i] + (beta == 0 ? 0.0 : beta * y[i]);
      }
    }
  }

  /// x (owned entries, on the domain map) with its ghosts behind: x's own data serially,
  /// else an import into a column-map vector (owned first: lattice/trilinos_solve.cpp).
  const double* with_ghosts(const Tpetra::Vector<SC, LO, GO, NO>& x) const {
    if (importer_.is_null()) return x.getData().getRawPtr();
    columns_->doImport(x, *importer_, Tpetra::INSERT);
    return columns_->getData(0).getRawPtr();
  }

  const NodeBlockMatrix& blocks() const { return *K_; }
  RCP<const Map> column_map() const { return column_map_; }
  RCP<const Import> importer() const { return importer_; }

 private:
  RCP<const Map> A_map_, column_map_;
  RCP<const Import> importer_;
  std::shared_ptr<const NodeBlockMatrix> K_;
  mutable RCP<MV> columns_;
  mutable std::vector<double> product_;
};

/// The reason MueLu's level-0 smoother is not the Chebyshev reproduced here, or "".
std::string unsupported_chebyshev(const Teuchos::ParameterList& list) {
  if (list.isParameter("chebyshev: textbook algorithm") &&
      list.get<bool>("chebyshev: textbook algorithm"))
    return "the textbook Chebyshev algorithm";
  if (list.isParameter("chebyshev: algorithm") &&
      list.get<std::string>("chebyshev: algorithm") != "first")
    return "Chebyshev algorithm \"" + list.get<std::string>("chebyshev: algorithm") + "\"";
  for (const char* name :
       {"chebyshev: use rowsumabs diagonal scaling", "chebyshev: operator inv diagonal"})
    if (list.isParameter(name)) return std::string("\"") + name + "\"";
  if (list.isParameter("chebyshev: zero starting solution") &&
      !list.get<bool>("chebyshev: zero starting solution"))
    return "a Chebyshev smoother without zero starting solution";
  return "";
}

/// The Ifpack2 smoother behind a level's smoother (MueLu wraps it in a TrilinosSmoother).
RCP<Ifpack2Smoother> ifpack2_smoother(const RCP<SmootherBase>& smoother) {
  auto direct = Teuchos::rcp_dynamic_cast<Ifpack2Smoother>(smoother);
  if (!direct.is_null()) return direct;
  auto wrapper = Teuchos::rcp_dynamic_cast<TrilinosSmoother>(smoother);
  if (wrapper.is_null()) return Teuchos::null;
  return Teuchos::rcp_dynamic_cast<Ifpack2Smoother>(wrapper->getSmoother());
}

template <class T>
T parameter_or(const Teuchos::ParameterList& list, const std::string& name, T fallback) {
  return list.isParameter(name) ? list.get<T>(name) : fallback;
}

/// MueLu's V-cycle (MueLu::Hierarchy::Iterate, MueLu 13.2) with level 0 on node blocks:
/// pre-smooth from zero, residual, restrict with Pᵀ, MueLu's cycle from level 1, prolongate,
/// post-smooth. The Chebyshev sweep is Ifpack2's recurrence (Ifpack2::Details::Chebyshev,
/// ifpackApplyImpl), each step one fused pass over the blocks.
class NodeBlockVCycle : public FineOperator {
 public:
  NodeBlockVCycle(RCP<Hierarchy> hierarchy, RCP<const NodeBlockOperator> K, RCP<XOperator> P,
                  RCP<const XImport> importer, int degree, double lambda_max, double ratio,
                  double boost, double min_diagonal, double scaling)
      : hierarchy_(std::move(hierarchy)),
        K_(std::move(K)),
        P_(std::move(P)),
        importer_(std::move(importer)),
        degree_(degree),
        lambda_max_(lambda_max),
        ratio_(ratio),
        boost_(boost),
        scaling_(scaling) {
    const NodeBlockMatrix& blocks = K_->blocks();
    const std::vector<double> d = blocks.diagonal();
    // Ifpack2's D⁻¹: a reciprocal with the threshold of "chebyshev: min diagonal value".
    const double floor = min_diagonal;
    d_inv_.resize(d.size());
    for (std::size_t i = 0; i < d.size(); ++i)
      d_inv_[i] = std::abs(d[i]) < floor ? 1.0 / floor : 1.0 / d[i];
    const RCP<const Map> column_map = K_->column_map();
    for (auto& buffer : x_) buffer = rcp(new MV(column_map, 1));
    w_.resize(blocks.rows());
    residual_ = rcp(new MV(K_->getDomainMap(), 1));
    using Factory = Xpetra::MultiVectorFactory<SC, LO, GO, NO>;
    coarse_rhs_ = Factory::Build(P_->getDomainMap(), 1);
    if (importer_.is_null()) {
      coarse_x_ = Factory::Build(P_->getDomainMap(), 1);
    } else {
      // Level 1 moved to other ranks (MueLu's repartitioning, P not rebalanced itself).
      coarse_imported_ = Factory::Build(importer_->getTargetMap(), 1);
      coarse_x_ = Factory::Build(importer_->getTargetMap(), 1);
      coarse_exported_ = Factory::Build(importer_->getSourceMap(), 1);
    }
  }

  RCP<const Map> getDomainMap() const override { return K_->getDomainMap(); }
  RCP<const Map> getRangeMap() const override { return K_->getRangeMap(); }

  void apply(const MV& R, MV& Z, Teuchos::ETransp mode = Teuchos::NO_TRANS,
             SC alpha = Teuchos::ScalarTraits<SC>::one(),
             SC beta = Teuchos::ScalarTraits<SC>::zero()) const override {
    if (alpha != 1 || beta != 0)
      throw std::logic_error("NodeBlockVCycle::apply: only Z = M⁻¹ R (as Belos applies it)");
    const std::size_t rows = K_->blocks().rows();
    for (std::size_t j = 0; j < R.getNumVectors(); ++j) {
      const double* b = R.getData(j).getRawPtr();
      // Pre-smoothing from zero.
      smooth(b, true);
      // Coarse-grid correction: r = b − A x, MueLu from level 1 on Pᵀ r, x += s P e.
      K_->blocks().residual(current(), b, residual_->getDataNonConst(0).getRawPtr());
      {
        const XTMV residual(residual_);
        P_->apply(residual, *coarse_rhs_, Teuchos::TRANS, 1.0, 0.0);
      }
      const XMV& correction = coarse_correction();
      {
        XTMV x(owned_view(current_));
        P_->apply(correction, x, Teuchos::NO_TRANS, scaling_, 1.0);
      }
      import_ghosts(current_);
      // Post-smoothing from there.
      smooth(b, false);
      std::memcpy(Z.getDataNonConst(j).getRawPtr(), current(), rows * sizeof(double));
    }
  }

 private:
  /// MueLu's cycle from level 1 on coarse_rhs_ (Hierarchy::Iterate's steps between the two
  /// smoothings): the correction on P's domain map.
  const XMV& coarse_correction() const {
    RCP<XMV> rhs = coarse_rhs_;
    if (!importer_.is_null()) {
      coarse_imported_->doImport(*coarse_rhs_, *importer_, Xpetra::INSERT);
      rhs = coarse_imported_;
    }
    RCP<MueLu::Level> coarse = hierarchy_->GetLevel(1);
    RCP<XOperator> Ac = coarse->Get<RCP<XOperator>>("A");
    if (!Ac.is_null()) {  // null on a rank outside level 1's subcommunicator
      const RCP<const Xpetra::Map<LO, GO, NO>> x_map = coarse_x_->getMap(), rhs_map = rhs->getMap();
      rhs->replaceMap(Ac->getRangeMap());
      coarse_x_->replaceMap(Ac->getDomainMap());
      hierarchy_->Iterate(*rhs, *coarse_x_, 1, true, 1);
      coarse_x_->replaceMap(x_map);
      rhs->replaceMap(rhs_map);
    }
    if (importer_.is_null()) return *coarse_x_;
    coarse_exported_->doExport(*coarse_x_, *importer_, Xpetra::INSERT);
    return *coarse_exported_;
  }

  const double* current() const { return x_[current_]->getData(0).getRawPtr(); }

  RCP<MV> owned_view(int buffer) const {
    return x_[buffer]->offsetViewNonConst(K_->getDomainMap(), 0);
  }

  void import_ghosts(int buffer) const {
    if (K_->importer().is_null()) return;
    RCP<MV> owned = owned_view(buffer);
    // The owned entries copy onto themselves (the column map starts with them).
    x_[buffer]->doImport(*owned, *K_->importer(), Tpetra::INSERT);
  }

  /// `degree_` Chebyshev steps on A x = b; from zero (x ← 0) or from the current x.
  void smooth(const double* b, bool from_zero) const {
    const NodeBlockMatrix& blocks = K_->blocks();
    const std::size_t rows = blocks.rows();
    const double alpha = lambda_max_ / ratio_, beta = boost_ * lambda_max_;
    const double delta = 2.0 / (beta - alpha), theta = 0.5 * (beta + alpha), s1 = theta * delta;
    auto step = [&](double c_r, double c_w) {
      const int next = 1 - current_;
      blocks.chebyshev_step(current(), b, d_inv_.data(), c_r, c_w, w_.data(),
                            x_[next]->getDataNonConst(0).getRawPtr());
      current_ = next;
      import_ghosts(current_);
    };
    if (from_zero) {
      // W = D⁻¹ b / θ and X = W, without a product.
      double* x = x_[current_]->getDataNonConst(0).getRawPtr();
      for (std::size_t i = 0; i < rows; ++i) x[i] = w_[i] = d_inv_[i] * b[i] / theta;
      import_ghosts(current_);
    } else {
      step(1.0 / theta, 0.0);
    }
    double rho = 1.0 / s1;
    for (int k = 1; k < degree_; ++k) {
      const double rho_next = 1.0 / (2.0 * s1 - rho);
      const double c_w = rho_next * rho, c_r = 2.0 * rho_next * delta;
      rho = rho_next;
      step(c_r, c_w);
    }
  }

  RCP<Hierarchy> hierarchy_;
  RCP<const NodeBlockOperator> K_;
  RCP<XOperator> P_;
  RCP<const XImport> importer_;  // level 1 rebalanced, null if not
  int degree_;
  double lambda_max_, ratio_, boost_, scaling_;
  std::vector<double> d_inv_;
  mutable RCP<MV> x_[2];  // ping-pong iterates on the column map (owned, then ghosts)
  mutable int current_ = 0;
  mutable std::vector<double> w_;
  mutable RCP<MV> residual_;
  mutable RCP<XMV> coarse_rhs_, coarse_x_, coarse_imported_, coarse_exported_;
};

}  // namespace

Teuchos::RCP<FineOperator> make_node_block_operator(const Teuchos::RCP<const FineMatrix>& A,
                                                    int dofs_per_node) {
  // The same on every rank: no vote needed.
  if (!NodeBlockMatrix::supports(dofs_per_node)) return Teuchos::null;
  const auto local = A->getLocalMatrixHost();
  const std::size_t rows = A->getNodeNumRows();
  // Tpetra's row offsets are size_t on this platform: read in place.
  static_assert(std::is_same_v<
                std::remove_const_t<std::remove_pointer_t<decltype(local.graph.row_map.data())>>,
                std::size_t>);
  // Whole nodes on every rank and a symmetric matrix (NodeBlockMatrix refuses the others),
  // else Tpetra's product; one vote for both.
  std::shared_ptr<const NodeBlockMatrix> K;
  int usable = A->getRowMap()->getMinGlobalIndex() % dofs_per_node == 0 ? 1 : 0;
  if (usable) {
    try {
      K = std::make_shared<const NodeBlockMatrix>(dofs_per_node, rows, local.graph.row_map.data(),
                                                  local.graph.entries.data(), local.values.data());
    } catch (const std::invalid_argument&) {
      usable = 0;
    }
  }
  int all_usable = 0;
  Teuchos::reduceAll(*A->getComm(), Teuchos::REDUCE_MIN, usable, Teuchos::outArg(all_usable));
  if (!all_usable) return Teuchos::null;
  return rcp(new NodeBlockOperator(A, std::move(K)));
}

Teuchos::RCP<FineOperator> make_node_block_vcycle(const Teuchos::RCP<FineOperator>& muelu,
                                                  const Teuchos::RCP<FineOperator>& blocks,
                                                  const Teuchos::ParameterList& muelu_parameters,
                                                  std::string& why_not) {
  why_not.clear();
  auto K = Teuchos::rcp_dynamic_cast<const NodeBlockOperator>(blocks);
  auto op = Teuchos::rcp_dynamic_cast<MueLu::TpetraOperator<SC, LO, GO, NO>>(muelu);
  if (K.is_null() || op.is_null() || op->GetHierarchy().is_null()) {
    why_not = "not a MueLu hierarchy on node blocks";
    return Teuchos::null;
  }
  RCP<Hierarchy> hierarchy = op->GetHierarchy();
  if (hierarchy->GetNumLevels() < 2) {
    why_not = "one level only";
    return Teuchos::null;
  }
  if (hierarchy->GetCycle() != MueLu::VCYCLE) {
    why_not = "not a V-cycle";
    return Teuchos::null;
  }
  RCP<MueLu::Level> fine = hierarchy->GetLevel(0), coarse = hierarchy->GetLevel(1);
  if (coarse->IsAvailable("Pbar") || !hierarchy->GetImplicitTranspose()) {
    why_not = "an explicit restriction to level 1";
    return Teuchos::null;
  }
  // Hierarchy::Iterate imports the restricted residual to a rebalanced level 1 unless P and R
  // were rebalanced themselves.
  RCP<const XImport> importer;
  if (coarse->IsAvailable("Importer")) importer = coarse->Get<RCP<const XImport>>("Importer");
  if (parameter_or<bool>(muelu_parameters, "repartition: rebalance P and R",
                         Hierarchy::GetDefaultPRrebalance()))
    importer = Teuchos::null;
  if (!fine->IsAvailable("PreSmoother") || !fine->IsAvailable("PostSmoother")) {
    why_not = "no pre- and post-smoother on level 0";
    return Teuchos::null;
  }
  RCP<Ifpack2Smoother> pre = ifpack2_smoother(fine->Get<RCP<SmootherBase>>("PreSmoother"));
  RCP<Ifpack2Smoother> post = ifpack2_smoother(fine->Get<RCP<SmootherBase>>("PostSmoother"));
  RCP<Chebyshev> chebyshev = pre.is_null()
                                 ? Teuchos::null
                                 : Teuchos::rcp_dynamic_cast<Chebyshev>(pre->getPreconditioner());
  if (post.is_null() || chebyshev.is_null() ||
      Teuchos::rcp_dynamic_cast<Chebyshev>(post->getPreconditioner()).is_null()) {
    why_not = "a level-0 smoother other than Ifpack2's Chebyshev";
    return Teuchos::null;
  }
  const Teuchos::ParameterList& list = pre->GetParameterList();
  if (!(list == post->GetParameterList())) {
    why_not = "different pre- and post-smoothers";
    return Teuchos::null;
  }
  why_not = unsupported_chebyshev(list);
  if (!why_not.empty()) return Teuchos::null;
  const int degree = parameter_or<int>(list, "chebyshev: degree", 1);
  const double ratio = parameter_or<double>(list, "chebyshev: ratio eigenvalue", 30.0);
  const double boost = parameter_or<double>(list, "chebyshev: boost factor", 1.1);
  const double min_diagonal = parameter_or<double>(list, "chebyshev: min diagonal value",
                                                   std::numeric_limits<double>::epsilon());
  const double lambda_max = chebyshev->getLambdaMaxForApply();
  if (!(lambda_max > 0) || !std::isfinite(lambda_max) || degree < 1) {
    why_not = "no positive λ_max estimate on level 0";
    return Teuchos::null;
  }
  const double scaling =
      parameter_or<double>(muelu_parameters, "coarse grid correction scaling factor", 1.0);
  RCP<XOperator> P = coarse->Get<RCP<XOperator>>("P");
  return rcp(new NodeBlockVCycle(hierarchy, K, P, importer, degree, lambda_max, ratio, boost,
                                 min_diagonal, scaling));
}

const NodeBlockMatrix* node_block_matrix(const Teuchos::RCP<FineOperator>& blocks) {
  auto K = Teuchos::rcp_dynamic_cast<const NodeBlockOperator>(blocks);
  return K.is_null() ? nullptr : &K->blocks();
}

void release_muelu_fine_level(const Teuchos::RCP<FineOperator>& muelu) {
  auto op = Teuchos::rcp_dynamic_cast<MueLu::TpetraOperator<SC, LO, GO, NO>>(muelu);
  if (op.is_null() || op->GetHierarchy().is_null() || op->GetHierarchy()->GetNumLevels() < 2)
    return;
  RCP<MueLu::Level> fine = op->GetHierarchy()->GetLevel(0);
  for (const char* name : {"PreSmoother", "PostSmoother", "Nullspace", "Coordinates", "A"}) {
    if (!fine->IsAvailable(name, MueLu::NoFactory::get())) continue;
    // Level::Delete refuses data still requested or never kept: those stay.
    try {
      fine->Delete(name, MueLu::NoFactory::get());
    } catch (const MueLu::Exceptions::RuntimeError&) {
    }
  }
}

}  // namespace forcechain::lattice::detail
