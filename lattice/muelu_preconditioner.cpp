#include "lattice/detail/muelu_preconditioner.h"

#include <MueLu_AmalgamationInfo.hpp>
#include <MueLu_CoalesceDropFactory.hpp>
#include <MueLu_CreateTpetraPreconditioner.hpp>
#include <MueLu_Factory.hpp>
#include <MueLu_FactoryManager.hpp>
#include <MueLu_HierarchyUtils.hpp>
#include <MueLu_LWGraph.hpp>
#include <MueLu_Level.hpp>
#include <MueLu_Monitor.hpp>
#include <MueLu_ParameterListInterpreter.hpp>
#include <MueLu_SingleLevelFactoryBase.hpp>
#include <MueLu_TpetraOperator.hpp>
#include <MueLu_Utilities.hpp>
#include <Xpetra_MapFactory.hpp>
#include <Xpetra_StridedMap.hpp>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace forcechain::lattice::detail {
namespace {

using SC = double;
using LO = MueLuMatrix::local_ordinal_type;
using GO = MueLuMatrix::global_ordinal_type;
using NO = MueLuMatrix::node_type;
using XMatrix = Xpetra::Matrix<SC, LO, GO, NO>;
using XMap = Xpetra::Map<LO, GO, NO>;
using XStridedMap = Xpetra::StridedMap<LO, GO, NO>;
using Amalgamation = MueLu::AmalgamationInfo<LO, GO, NO>;
using Graph = MueLu::LWGraph<LO, GO, NO>;
using Utilities = MueLu::Utilities<SC, LO, GO, NO>;
using Teuchos::ArrayRCP;
using Teuchos::RCP;
using Teuchos::rcp;

// The striding of a level's matrix as MueLu's AmalgamationFactory reads it: without a strided
// row map, one DOF per node.
struct Striding {
  LO full_block_size = 1;
  GO offset = 0;
  LO block_id = -1;
  LO strided_offset = 0;
  LO strided_block_size = 1;
};

Striding striding_of(const XMatrix& A) {
  Striding s;
  if (!A.IsView("stridedMaps")) return s;
  const auto map = Teuchos::rcp_dynamic_cast<const XStridedMap>(A.getRowMap("stridedMaps"));
  if (map.is_null()) return s;
  s.full_block_size = static_cast<LO>(map->getFixedBlockSize());
  s.offset = map->getOffset();
  s.block_id = map->getStridedBlockId();
  s.strided_block_size = s.full_block_size;
  if (s.block_id > -1) {
    const std::vector<std::size_t> data = map->getStridingData();
    for (LO j = 0; j < s.block_id; ++j) s.strided_offset += static_cast<LO>(data[std::size_t(j)]);
    s.strided_block_size = static_cast<LO>(data[std::size_t(s.block_id)]);
  }
  return s;
}

// AmalgamationFactory::AmalgamateMap: the node map of a DOF map (nodes in order of first
// appearance) and each DOF's local node. A node's DOFs are adjacent in our maps, so the last
// node is checked before the hash (MueLu looks every DOF up in a std::map).
RCP<const XMap> amalgamate(const XMap& dofs, const Striding& s, Teuchos::Array<LO>& translation) {
  const GO base = dofs.getIndexBase();
  const auto elements = dofs.getNodeElementList();
  translation.resize(elements.size());
  Teuchos::Array<GO> nodes;
  std::unordered_map<GO, LO> local_node;
  local_node.reserve(std::size_t(elements.size()) / std::size_t(s.full_block_size) + 1);
  GO last_node = 0;
  LO last_local = -1;
  for (Teuchos::Ordinal i = 0; i < elements.size(); ++i) {
    const GO node = (elements[i] - s.offset - base) / s.full_block_size + base;
    if (last_local >= 0 && node == last_node) {
      translation[i] = last_local;
      continue;
    }
    const auto [it, inserted] = local_node.emplace(node, static_cast<LO>(nodes.size()));
    if (inserted) nodes.push_back(node);
    translation[i] = last_local = it->second;
    last_node = node;
  }
  return Xpetra::MapFactory<LO, GO, NO>::Build(
      dofs.lib(), Teuchos::OrdinalTraits<Xpetra::global_size_t>::invalid(), nodes().getConst(),
      base, dofs.getComm());
}

// A factory's valid parameters: the factories of its inputs (MueLu's convention).
RCP<const Teuchos::ParameterList> inputs(std::initializer_list<const char*> names) {
  auto list = rcp(new Teuchos::ParameterList);
  for (const char* name : names)
    list->set<RCP<const MueLu::FactoryBase>>(name, Teuchos::null, "factory of this input");
  return list;
}

// MueLu's AmalgamationFactory ("UnAmalgamationInfo"), with the map amalgamation above.
class FastAmalgamationFactory : public MueLu::SingleLevelFactoryBase {
 public:
  RCP<const Teuchos::ParameterList> GetValidParameterList() const override { return inputs({"A"}); }
  void DeclareInput(MueLu::Level& level) const override { Input(level, "A"); }
  void Build(MueLu::Level& level) const override {
    MueLu::FactoryMonitor monitor(*this, "Build (forcechain amalgamation)", level);
    const auto A = Get<RCP<XMatrix>>(level, "A");
    const Striding s = striding_of(*A);
    RCP<Amalgamation> info;
    if (s.full_block_size > 1) {
      auto rows = rcp(new Teuchos::Array<LO>), columns = rcp(new Teuchos::Array<LO>);
      const auto node_rows = amalgamate(*A->getRowMap(), s, *rows);
      const auto node_columns = amalgamate(*A->getColMap(), s, *columns);
      info = rcp(new Amalgamation(rows, columns, node_rows, node_columns, A->getColMap(),
                                  s.full_block_size, s.offset, s.block_id, s.strided_offset,
                                  s.strided_block_size));
    } else {
      info = rcp(new Amalgamation(Teuchos::null, Teuchos::null, A->getRowMap(), A->getColMap(),
                                  A->getColMap(), s.full_block_size, s.offset, s.block_id,
                                  s.strided_offset, s.strided_block_size));
    }
    Set(level, "UnAmalgamationInfo", info);
  }
};

// CoalesceDropFactory's blocked "classical" case (MueLu 13.2, lightweight wrap, drop tolerance
// > 0, several DOFs per node): node i is linked to node j if some DOF entry has
// a_kl² > tol²·|a_kk·a_ll| (or is a diagonal); a node whose DOF rows are all Dirichlet rows
// (greedy: any of them) has itself only; a node left with itself only is a boundary node. The
// same graph, from the local CSR arrays in one pass.
class FastStrengthGraphFactory : public MueLu::SingleLevelFactoryBase {
 public:
  FastStrengthGraphFactory(double drop_tolerance, double dirichlet_threshold, bool greedy)
      : tolerance_(drop_tolerance), dirichlet_threshold_(dirichlet_threshold), greedy_(greedy) {}
  RCP<const Teuchos::ParameterList> GetValidParameterList() const override {
    return inputs({"A", "UnAmalgamationInfo"});
  }
  void DeclareInput(MueLu::Level& level) const override {
    Input(level, "A");
    Input(level, "UnAmalgamationInfo");
  }
  void Build(MueLu::Level& level) const override {
    MueLu::FactoryMonitor monitor(*this, "Build (forcechain strength graph)", level);
    const auto A = Get<RCP<XMatrix>>(level, "A");
    const auto info = Get<RCP<Amalgamation>>(level, "UnAmalgamationInfo");
    if (A->GetFixedBlockSize() < 2)
      throw std::logic_error("forcechain strength graph: one DOF per node (MueLu's case)");
    const Striding s = striding_of(*A);
    const LO block = s.block_id > -1 ? s.strided_block_size : A->GetFixedBlockSize();
    const Teuchos::Array<LO>& column_node = *info->getColTranslation();
    const LO nodes = static_cast<LO>(info->getNodeRowMap()->getNodeNumElements());

    const ArrayRCP<const bool> dirichlet_dof =
        Utilities::DetectDirichletRows(*A, dirichlet_threshold_);
    const ArrayRCP<const SC> diagonal = Utilities::GetMatrixOverlappedDiagonal(*A)->getData(0);
    const auto local = Utilities::Op2TpetraCrs(*A).getLocalMatrixHost();
    const double t2 = tolerance_ * tolerance_;

    ArrayRCP<LO> row_start(std::size_t(nodes) + 1), columns(A->getNodeNumEntries());
    ArrayRCP<bool> boundary(std::size_t(nodes), false);
    std::vector<LO> linked;
    std::size_t kept = 0;
    row_start[0] = 0;
    for (LO node = 0; node < nodes; ++node) {
      bool all = true, any = false;
      for (LO j = 0; j < block; ++j) {
        const bool d = dirichlet_dof[std::size_t(node * block + j)];
        all = all && d;
        any = any || d;
      }
      linked.clear();
      if (greedy_ ? any : all) {
        linked.push_back(node);
      } else {
        for (LO j = 0; j < block; ++j) {
          const LO row = node * block + j;
          LO previous = -1;
          for (auto e = local.graph.row_map(row); e < local.graph.row_map(row + 1); ++e) {
            const LO col = local.graph.entries(e);
            const SC v = local.values(e);
            if (v * v > std::abs(t2 * diagonal[col] * diagonal[row]) || col == row) {
              const LO n = column_node[col];
              if (n != previous) linked.push_back(previous = n);
            }
          }
        }
        std::sort(linked.begin(), linked.end());
        linked.erase(std::unique(linked.begin(), linked.end()), linked.end());
      }
      for (LO n : linked) columns[kept++] = n;
      if (linked.size() == 1) boundary[std::size_t(node)] = true;
      row_start[std::size_t(node) + 1] = static_cast<LO>(kept);
    }
    columns.resize(kept);
    auto graph = rcp(new Graph(row_start, columns, info->getNodeRowMap(), info->getNodeColMap(),
                               "amalgamated graph of A"));
    graph->SetBoundaryNodeMap(boundary);
    Set(level, "Filtering", true);
    Set(level, "Graph", RCP<MueLu::GraphBase<LO, GO, NO>>(graph));
    Set(level, "DofsPerNode", A->GetFixedBlockSize());
  }

 private:
  double tolerance_, dirichlet_threshold_;
  bool greedy_;
};

// Rewires the aggregation of every level whose graph comes from a CoalesceDropFactory doing
// what FastStrengthGraphFactory does; returns how many.
int use_fast_graph(MueLu::HierarchyManager<SC, LO, GO, NO>& manager) {
  using Manager = MueLu::FactoryManager<SC, LO, GO, NO>;
  std::set<const void*> seen;
  int rewired = 0;
  for (std::size_t level = 0; level < manager.getNumFactoryManagers(); ++level) {
    const auto fm = Teuchos::rcp_dynamic_cast<Manager>(manager.GetFactoryManager(int(level)));
    if (fm.is_null() || !seen.insert(fm.get()).second) continue;
    const auto drop = Teuchos::rcp_dynamic_cast<const MueLu::CoalesceDropFactory<SC, LO, GO, NO>>(
        fm->GetFactory("Graph"));
    const auto aggregation =
        Teuchos::rcp_dynamic_cast<MueLu::Factory>(fm->GetFactoryNonConst("Aggregates"));
    if (drop.is_null() || aggregation.is_null()) continue;
    const Teuchos::ParameterList& p = drop->GetParameterList();
    const double tolerance = p.get<double>("aggregation: drop tol");
    if (!p.get<bool>("lightweight wrap") ||
        p.get<std::string>("aggregation: drop scheme") != "classical" || tolerance == 0 ||
        p.get<double>("aggregation: row sum drop tol") > 0)
      continue;
    auto amalgamation = rcp(new FastAmalgamationFactory);
    auto graph = rcp(new FastStrengthGraphFactory(tolerance,
                                                  p.get<double>("aggregation: Dirichlet threshold"),
                                                  p.get<bool>("aggregation: greedy Dirichlet")));
    graph->SetFactory("UnAmalgamationInfo", amalgamation);
    aggregation->SetFactory("Graph", graph);
    aggregation->SetFactory("DofsPerNode", graph);
    fm->SetFactory("Graph", graph);
    fm->SetFactory("UnAmalgamationInfo", amalgamation);  // the tentative prolongator's
    ++rewired;
  }
  return rewired;
}

}  // namespace

Teuchos::RCP<MueLuOperator> create_muelu_preconditioner(const Teuchos::RCP<MueLuMatrix>& A,
                                                        Teuchos::ParameterList& parameters,
                                                        bool reference_graph, int& levels_rewired) {
  levels_rewired = 0;
  if (reference_graph)
    return MueLu::CreateTpetraPreconditioner<SC, LO, GO, NO>(
        Teuchos::rcp_static_cast<MueLuOperator>(A), parameters);
  // MueLu::CreateTpetraPreconditioner and CreateXpetraPreconditioner (13.2), with the rewiring
  // between the creation of the factories and the setup.
  RCP<XMatrix> X = MueLu::TpetraCrs_To_XpetraMatrix<SC, LO, GO, NO>(A);
  Teuchos::ParameterList& user = parameters.sublist("user data");
  if (user.isParameter("Coordinates")) {
    using Coordinates = Tpetra::MultiVector<double, LO, GO, NO>;
    user.set("Coordinates", MueLu::TpetraMultiVector_To_XpetraMultiVector<double, LO, GO, NO>(
                                user.get<RCP<Coordinates>>("Coordinates")));
  }
  if (user.isParameter("Nullspace")) {
    using Modes = Tpetra::MultiVector<SC, LO, GO, NO>;
    user.set("Nullspace", MueLu::TpetraMultiVector_To_XpetraMultiVector<SC, LO, GO, NO>(
                              user.get<RCP<Modes>>("Nullspace")));
  }
  Teuchos::ParameterList serial, non_serial;
  MueLu::ExtractNonSerializableData(parameters, serial, non_serial);
  auto manager = rcp(
      new MueLu::ParameterListInterpreter<SC, LO, GO, NO>(serial, X->getDomainMap()->getComm()));
  auto hierarchy = manager->CreateHierarchy();
  hierarchy->setlib(X->getDomainMap()->lib());
  MueLu::HierarchyUtils<SC, LO, GO, NO>::AddNonSerializableDataToHierarchy(*manager, *hierarchy,
                                                                           non_serial);
  hierarchy->GetLevel(0)->Set("A", X);
  hierarchy->SetProcRankVerbose(X->getDomainMap()->getComm()->getRank());
  levels_rewired = use_fast_graph(*manager);
  manager->SetupHierarchy(*hierarchy);
  return rcp(new MueLu::TpetraOperator<SC, LO, GO, NO>(hierarchy));
}

}  // namespace forcechain::lattice::detail
