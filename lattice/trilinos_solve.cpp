// The Trilinos side of the LEM solve: Tpetra matrix from the distributed CSR rows, symmetric
// Jacobi scaling, Belos CG with MueLu smoothed aggregation (or Amesos2 KLU2), the true residual.
// The only translation unit of the lattice module that includes Trilinos (compile time).
#include <Amesos2.hpp>
#include <BelosLinearProblem.hpp>
#include <BelosPseudoBlockCGSolMgr.hpp>
#include <BelosTpetraAdapter.hpp>
#include <Teuchos_DefaultMpiComm.hpp>
#include <Teuchos_XMLParameterListHelpers.hpp>
#include <Tpetra_Core.hpp>
#include <Tpetra_CrsMatrix.hpp>
#include <Tpetra_Map.hpp>
#include <Tpetra_MultiVector.hpp>
#include <Tpetra_Vector.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "core/errors.h"
#include "lattice/detail/fine_level.h"
#include "lattice/detail/muelu_preconditioner.h"
#include "lattice/detail/particle_coarse_space.h"
#include "lattice/lem_solver.h"
#include "lattice/node_block_matrix.h"

namespace forcechain::lattice {

struct TrilinosScope::Impl {
  std::unique_ptr<Tpetra::ScopeGuard> guard;
};

TrilinosScope::TrilinosScope(MPI_Comm comm) : impl_(std::make_unique<Impl>()) {
  if (!Tpetra::isInitialized()) {
    // Tpetra initialises Kokkos too, and leaves MPI alone since it is already initialised.
    static char program[] = "forcechain";
    static char* arguments[] = {program, nullptr};
    int argc = 1;
    char** argv = arguments;
    impl_->guard = std::make_unique<Tpetra::ScopeGuard>(&argc, &argv, comm);
  }
}

TrilinosScope::TrilinosScope(int* argc, char*** argv, MPI_Comm comm)
    : impl_(std::make_unique<Impl>()) {
  if (!Tpetra::isInitialized())
    impl_->guard = std::make_unique<Tpetra::ScopeGuard>(argc, argv, comm);
}

TrilinosScope::~TrilinosScope() = default;

namespace detail {
namespace {

using Scalar = double;
using Map = Tpetra::Map<>;
using LO = Map::local_ordinal_type;   // int on this platform (design.md pitfalls)
using GO = Map::global_ordinal_type;  // long long
using Matrix = Tpetra::CrsMatrix<Scalar, LO, GO>;
using Vector = Tpetra::Vector<Scalar, LO, GO>;
using MV = Tpetra::MultiVector<Scalar, LO, GO>;
using OP = Tpetra::Operator<Scalar, LO, GO>;
using Teuchos::RCP;
using Teuchos::rcp;

// The Kokkos view types of the local matrix's arrays, by element type (SolverArray's owners).
template <class T>
struct ViewOf;
template <>
struct ViewOf<std::size_t> {
  using type = Matrix::local_graph_device_type::row_map_type::non_const_type;
};
template <>
struct ViewOf<int> {
  using type = Matrix::local_graph_device_type::entries_type::non_const_type;
};
template <>
struct ViewOf<double> {
  using type = Matrix::local_matrix_device_type::values_type;
};

// The owning view of an array, cut to its size.
template <class T>
typename ViewOf<T>::type view_of(const SolverArray<T>& array) {
  using View = typename ViewOf<T>::type;
  if (!array.owner()) return View("empty", 0);
  const View& whole = *std::static_pointer_cast<View>(array.owner());
  return Kokkos::subview(whole, Kokkos::pair<std::size_t, std::size_t>(0, array.size()));
}

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// The Tpetra matrix of this rank's CSR rows, on the system's own arrays (the Kokkos views
/// that own them, shared, so the matrix's values are the system's), with the column Map
/// made here: this rank's rows, then the other ranks' columns ascending, Tpetra's order. So
/// no global index is hashed or sorted in Tpetra (inserting the rows by global index and
/// fillComplete is a large part of the setup), and nothing is copied (a copy is fresh memory
/// the size of the matrix, expensive to touch on the project's VM: bench/README.md). The
/// global columns become local in place; serially they already are.
Teuchos::RCP<Matrix> build_matrix(DistributedSystem& system, const RCP<const Map>& map) {
  const std::size_t rows = system.rhs.size();
  const long long first = system.first_row, last = first + static_cast<long long>(rows);
  if (system.row_start.size() != rows + 1 || system.row_start[rows] != system.column.size() ||
      system.column.size() != system.value.size())
    throw std::logic_error("build_matrix: the CSR arrays do not match the row count");
  std::vector<GO> ghosts;
  for (int c : system.column)
    if (c < first || c >= last) ghosts.push_back(static_cast<GO>(c));
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  RCP<const Map> column_map = map;
  if (!ghosts.empty()) {
    std::vector<GO> columns(rows + ghosts.size());
    for (std::size_t r = 0; r < rows; ++r) columns[r] = static_cast<GO>(first + r);
    std::copy(ghosts.begin(), ghosts.end(), columns.begin() + std::ptrdiff_t(rows));
    const auto invalid = Teuchos::OrdinalTraits<Tpetra::global_size_t>::invalid();
    column_map =
        rcp(new Map(invalid, Teuchos::ArrayView<const GO>(columns), GO(0), map->getComm()));
    // An ascending row is [ghosts below first][owned][ghosts above]; in local indices the
    // owned come first, so the row is rotated: [owned][ghosts below][ghosts above].
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t begin = system.row_start[r], end = system.row_start[r + 1];
      std::size_t below = begin;
      int previous = -1;
      for (std::size_t e = begin; e < end; ++e) {
        const int c = system.column[e];
        if (c <= previous)
          throw std::logic_error("build_matrix: row " + std::to_string(first + long(r)) +
                                 " is not ascending by column");
        previous = c;
        if (c < first) ++below;
        system.column[e] =
            c >= first && c < last
                ? static_cast<int>(c - first)
                : static_cast<int>(
                      rows + std::size_t(std::lower_bound(ghosts.begin(), ghosts.end(), GO(c)) -
                                         ghosts.begin()));
      }
      std::size_t owned_end = below;
      while (owned_end < end && system.column[owned_end] < static_cast<int>(rows)) ++owned_end;
      std::rotate(system.column.begin() + std::ptrdiff_t(begin),
                  system.column.begin() + std::ptrdiff_t(below),
                  system.column.begin() + std::ptrdiff_t(owned_end));
      std::rotate(system.value.begin() + std::ptrdiff_t(begin),
                  system.value.begin() + std::ptrdiff_t(below),
                  system.value.begin() + std::ptrdiff_t(owned_end));
    }
  }
#ifndef NDEBUG
  for (std::size_t r = 0; ghosts.empty() && r < rows; ++r)
    for (std::size_t e = system.row_start[r] + 1; e < system.row_start[r + 1]; ++e)
      if (system.column[e] <= system.column[e - 1])
        throw std::logic_error("build_matrix: row " + std::to_string(r) +
                               " is not ascending by column");
#endif
  static_assert(std::is_same_v<LO, int>, "the system's 32-bit columns are Tpetra's local ones");
  auto A = rcp(new Matrix(map, column_map, view_of(system.row_start), view_of(system.column),
                          view_of(system.value)));
  A->expertStaticFillComplete(map, map);
  return A;
}

/// The balancing (BNN) form of a preconditioner B with the exact coarse space Q = Z E⁻¹ Zᵀ:
/// M⁻¹ = Q + (I − Q A) B (I − A Q), symmetric positive definite with B, for CG. The
/// eigenvalues that B leaves small on Z (near-mechanisms of particles) go to one. Its products
/// with A go through W = A Z (ParticleCoarseSpace::project), so an application costs B, two
/// coarse solves and two products with W.
class DeflatedPreconditioner : public OP {
 public:
  DeflatedPreconditioner(RCP<const OP> B, std::shared_ptr<const ParticleCoarseSpace> coarse)
      : B_(std::move(B)), coarse_(std::move(coarse)) {}
  RCP<const Map> getDomainMap() const override { return B_->getDomainMap(); }
  RCP<const Map> getRangeMap() const override { return B_->getRangeMap(); }
  void apply(const MV& X, MV& Y, Teuchos::ETransp mode = Teuchos::NO_TRANS,
             Scalar alpha = Teuchos::ScalarTraits<Scalar>::one(),
             Scalar beta = Teuchos::ScalarTraits<Scalar>::zero()) const override {
    if (mode != Teuchos::NO_TRANS || alpha != 1.0 || beta != 0.0)
      throw std::logic_error("DeflatedPreconditioner: only Y = M⁻¹ X");
    if (y_.is_null()) {
      y_ = rcp(new MV(getRangeMap(), 1));
      t_ = rcp(new MV(getRangeMap(), 1));
      z_ = rcp(new MV(getRangeMap(), 1));
    }
    for (std::size_t j = 0; j < X.getNumVectors(); ++j) {
      const auto x = X.getVector(j);
      auto out = Y.getVectorNonConst(j);
      coarse_->project(x->getData().getRawPtr(), y_->getDataNonConst(0).getRawPtr(),
                       t_->getDataNonConst(0).getRawPtr());  // y = Q x, t = A y
      t_->update(1.0, *x, -1.0);                             // t = x − A y
      B_->apply(*t_, *z_);                                   // z = B t
      out->update(1.0, *y_, 1.0, *z_, 0.0);
      coarse_->subtract_projected_product(z_->getData(0).getRawPtr(),
                                          out->getDataNonConst().getRawPtr());  // y + z − Q A z
    }
  }

 private:
  RCP<const OP> B_;
  std::shared_ptr<const ParticleCoarseSpace> coarse_;
  mutable RCP<MV> y_, t_, z_;
};

RCP<MV> to_vector(const std::vector<double>& values, const RCP<const Map>& map) {
  auto v = rcp(new MV(map, 1));
  auto data = v->getDataNonConst(0);
  for (std::size_t i = 0; i < values.size(); ++i) data[i] = values[i];
  return v;
}

/// Chebyshev smoother parameters in `list` (the top level or a "level N" sublist): `degree`,
/// the smoothed range λ_max/ratio…λ_max, and a safe λ_max estimate (see muelu_parameters).
void set_chebyshev(Teuchos::ParameterList& list, int degree, double ratio) {
  Teuchos::ParameterList& c = list.sublist("smoother: params");
  c.set("chebyshev: degree", degree);
  c.set("chebyshev: ratio eigenvalue", ratio);
  c.set("eigen-analysis: type", "cg");
  c.set("chebyshev: eigenvalue max iterations", 10);
  c.set("chebyshev: boost factor", 1.2);
}

/// Rows of the coarsest level, solved by KLU2: about where the particles have become single
/// aggregates (level 3 of the lattice hierarchy, 1.5-2 % of the rows), before coarsening stalls
/// on the matrix nodes that have no strong neighbour (below it, levels shrink by a few percent
/// each, every one with its expensive smoother); 2000 to 60 000 rows (bench/README.md, "LEM solver
/// defaults").
int coarse_max_rows(long long global_rows) {
  return static_cast<int>(std::clamp<long long>(global_rows / 40, 2000, 60000));
}

/// The lattice defaults (see the report in solve_distributed), then the XML "MueLu" sublist.
Teuchos::ParameterList muelu_parameters(int dofs_per_node, int ranks, bool coordinates,
                                        long long global_rows, bool deflated,
                                        const Teuchos::ParameterList* xml) {
  Teuchos::ParameterList p;
  p.set("verbosity", "none");
  p.set("number of equations", dofs_per_node);
  p.set("multigrid algorithm", "sa");
  p.set("aggregation: type", "uncoupled");
  // Aggregation that follows the stiff phase (design.md pitfalls). On the Jacobi-scaled matrix
  // a particle-particle entry is O(0.1-1), a particle-matrix one ~sqrt(k^m/k^p) and a contact
  // bond ~k^m/k^p, so a drop tolerance keeps aggregates inside particles (or bridges) from
  // contrast ~100 up. The serial hierarchy below (also used at np > 1 with node coordinates)
  // has a tentative level-1 prolongator, which interpolates a particle's rigid motions only if
  // its aggregates stay inside it: hence the stronger dropping there (bench/README.md, "LEM solver
  // defaults").
  p.set("aggregation: drop tol", ranks > 1 && !coordinates ? 0.05 : 0.15);
  // A node (or, on coarse levels, a whole particle) left without strong neighbours is flagged
  // "Dirichlet" by MueLu and dropped from the coarse space; keep it as a singleton aggregate.
  p.set("aggregation: preserve Dirichlet points", true);
  // Smooth the prolongator with the full matrix: the filtered (lumped) matrix breaks the
  // rigid-body modes of each particle at the relative size of the dropped intra-particle
  // entries (~1e-3), which at contrast 10^6 leaves the lowest modes (energy ~1e-11 on the
  // scaled matrix) out of the coarse space.
  p.set("sa: use filtered matrix", false);
  p.set("transpose: use implicit", true);
  // Chebyshev: symmetric and the same on any number of ranks (unlike Gauss–Seidel, which is
  // processor-local in parallel). Its λ_max of D⁻¹A must not fall short, or the polynomial
  // turns negative on the top of the spectrum and CG breaks down (p·Ap ≤ 0): a few power
  // iterations underestimate it on beam lattices. Lanczos (CG) steps converge to λ_max faster
  // than power steps, and the 1.2 boost covers what they miss.
  p.set("smoother: type", "CHEBYSHEV");
  // Degree 3 on every level; the serial branch below sets other degrees on levels 0, 2 and 3+.
  set_chebyshev(p, 3, 20);
  p.set("repartition: enable", false);
  p.set("cycle type", "V");
  if (ranks > 1 && coordinates) {
    // The serial hierarchy below, with every level under 30 000 rows (level 3 on from a few
    // hundred particles, and always the coarsest) moved to one rank (a subcommunicator of one),
    // where KLU2 is right (design.md pitfalls: wrong on several ranks). MueLu's repartitioning
    // asks for the node coordinates even when it makes one partition. Those levels hold < 2 %
    // of the nonzeros, so one rank doing them costs little, and the iterations stay the serial
    // ones (the branch below, without coordinates, needs dense coarse levels: bench/README.md, "LEM
    // solver defaults").
    p.set("repartition: enable", true);
    p.set("repartition: partitioner", "zoltan2");
    p.set("repartition: start level", 1);
    // Level 0 is never moved: a system small enough to be the coarse level itself would go to
    // KLU2 on all ranks. Coarsen it at least once. The coarse level (see the serial branch) is
    // always below the one-rank threshold, so KLU2 never runs on several ranks.
    const int coarse_rows =
        static_cast<int>(std::min<long long>(coarse_max_rows(global_rows), global_rows / 4));
    p.set("coarse: max size", std::max(1, coarse_rows));
    p.set("repartition: min rows per proc", std::max(30000, coarse_rows + 1));
  }
  if (ranks > 1 && !coordinates) {
    // design.md pitfalls: Amesos2 (hence MueLu's default direct coarse solve) is wrong with
    // several ranks on this platform; an iterative coarse level on a small coarse problem is
    // right and converges in about the serial iteration count.
    p.set("coarse: type", "RELAXATION");
    p.sublist("coarse: params").set("relaxation: type", "Symmetric Gauss-Seidel");
    p.sublist("coarse: params").set("relaxation: sweeps", 4);
    p.set("coarse: max size", 200);
    // Smoothed prolongators on every level here (the serial branch below has unsmoothed
    // coarse levels): with unsmoothed ones and this inexact coarse solve the iterations grow
    // several-fold, most at high contrast, and a W-cycle does not recover them (bench/README.md,
    // "LEM solver defaults").
  } else {
    p.set("coarse: type", "KLU2");
    if (!p.isParameter("coarse: max size")) p.set("coarse: max size", coarse_max_rows(global_rows));
    // Unsmoothed (tentative) prolongators from level 3 down: the coarse levels stay sparse.
    // With the drop tolerance, the soft matrix nodes have no strong neighbour and stay singleton
    // aggregates until the particles are one aggregate each; smoothing their prolongator
    // columns widens the stencil by a ring of aggregates per level, and the coarse operators
    // fill up (hundreds of nonzeros per row, a setup that grows far faster than N). Level 3 is
    // where the particles become single aggregates; aggregating across particles there instead
    // fails at high contrast (bench/README.md, "LEM solver defaults").
    // ("level N" configures the aggregation of level N-1 into level N; "max levels" is 10.)
    for (int level = 3; level < 10; ++level)
      p.sublist("level " + std::to_string(level)).set("sa: damping factor", 0.0);
    // The smoothed level's damping ω/λ_max: MueLu divides ω by the λ_max the Chebyshev
    // smoother cached, which is its estimate times the boost factor 1.2, so MueLu's ω = 4/3 is
    // 1.11 of the estimate; 1.8 (1.5 of it) took the fewest iterations of the values tried
    // (bench/README.md, "LEM solver defaults").
    p.sublist("level 2").set("sa: damping factor", 1.8);
    // In 3D the smoothed level-2 prolongator fills its level up (470 nonzeros a row on the
    // reference 3D sample, 40 % of the fine level's): its smoothing and Galerkin product cost
    // most of the setup and its sweeps as much as the fine level's. Unsmoothed there, the
    // iterations the weaker coarse space costs are the particles' near-mechanisms, which the
    // particle coarse space (ParticleCoarseSpace) takes exactly; without it, the smoothed one
    // (bench/README.md, "LEM solver defaults").
    if (dofs_per_node == 6 && deflated) p.sublist("level 2").set("sa: damping factor", 0.0);
    // The Galerkin products in one pass (Tpetra's R·A·P kernel) rather than A·P first: A·P of
    // the tentative level-1 prolongator was the peak of the 3D solve's memory (0.48 GB at
    // 0.5M DOF, as much as A itself; bench/README.md, "3D size series").
    if (dofs_per_node == 6) p.set("rap: triple product", true);
    // A tentative (unsmoothed) prolongator on level 1 too: the smoothed one costs most of the
    // setup (its smoothing and the level-1 Galerkin product) and doubles level 1's nonzeros
    // per row. With the drop tolerance of 0.15 above, the aggregates stay inside particles and
    // the tentative prolongator still interpolates their rigid motions, so the iterations fall
    // too (bench/README.md, "LEM solver defaults").
    p.sublist("level 1").set("sa: damping factor", 0.0);
    // Stronger smoothing where the levels are small. The unsmoothed particle-level aggregates
    // of levels 3+ make a weaker coarse space, and with degree 3 there the V-cycle loses accuracy
    // with each level a growing sample adds (iterations rising with N). Those levels hold under 2 %
    // of the fine level's nonzeros, so the extra sweeps cost little (not so with the dense
    // coarse levels of the parallel branch above).
    // Degree 3 on the fine level too: with the tentative level-1 prolongator, degree 2 there
    // makes the iterations depend on the lattice's realization, for no gain in time on average
    // (bench/README.md, "LEM solver defaults").
    set_chebyshev(p.sublist("level 0"), 3, 20);
    set_chebyshev(p.sublist("level 2"), 4, 20);
    for (int level = 3; level < 10; ++level)
      set_chebyshev(p.sublist("level " + std::to_string(level)), 16, 60);
  }
  if (xml) {
    // A smoother or coarse solver chosen in the XML file comes with its own parameters (or
    // Ifpack2's defaults), not with those of the default one; a smoother set there for all
    // levels replaces the per-level ones above too.
    for (const char* kind : {"smoother", "coarse"}) {
      const std::string type = std::string(kind) + ": type",
                        params = std::string(kind) + ": params";
      if (xml->isParameter(type) && xml->get<std::string>(type) != p.get<std::string>(type))
        p.remove(params, false);
    }
    if (xml->isParameter("smoother: type") || xml->isSublist("smoother: params"))
      for (int level = 0; level < 10; ++level)
        if (p.isSublist("level " + std::to_string(level)))
          p.sublist("level " + std::to_string(level)).remove("smoother: params", false);
    p.setParameters(*xml);
  }
  return p;
}

std::string describe_muelu(const Teuchos::ParameterList& p) {
  std::ostringstream s;
  auto get = [&](const std::string& name) -> std::string {
    if (!p.isParameter(name)) return "default";
    std::ostringstream v;
    v << p.getEntry(name).getAny(false);
    return v.str();
  };
  // Where MueLu reads a level's entry: its "level N" sublist, else the top-level list.
  auto lists_of = [&](int level) {
    const std::string name = "level " + std::to_string(level);
    return std::array<const Teuchos::ParameterList*, 2>{
        p.isSublist(name) ? &p.sublist(name) : nullptr, &p};
  };
  // The smoother's degree on levels 0-3.
  auto degree_on = [&](int level) -> std::string {
    for (const Teuchos::ParameterList* list : lists_of(level))
      if (list && list->isSublist("smoother: params") &&
          list->sublist("smoother: params").isType<int>("chebyshev: degree"))
        return std::to_string(list->sublist("smoother: params").get<int>("chebyshev: degree"));
    return "-";
  };
  // The prolongator damping on levels 1-3 (0: tentative, unsmoothed).
  auto damping_on = [&](int level) -> std::string {
    for (const Teuchos::ParameterList* list : lists_of(level))
      if (list && list->isType<double>("sa: damping factor")) {
        std::ostringstream v;
        v << list->get<double>("sa: damping factor");
        return v.str();
      }
    return "default";
  };
  s << "MueLu " << get("multigrid algorithm") << " (" << get("number of equations")
    << " equations per node, rigid-body near-nullspace, smoother " << get("smoother: type")
    << " degree " << degree_on(0) << "/" << degree_on(1) << "/" << degree_on(2) << "/"
    << degree_on(3) << " on levels 0/1/2/3+"
    << ", drop tol " << get("aggregation: drop tol") << ", prolongator damping " << damping_on(1)
    << "/" << damping_on(2) << "/" << damping_on(3) << " on levels 1/2/3+ (0: unsmoothed)"
    << (get("repartition: enable") == "1"
            ? ", levels < " + get("repartition: min rows per proc") + " rows on one rank"
            : "")
    << ", " << get("cycle type") << "-cycle, coarse " << get("coarse: type")
    << " <= " << get("coarse: max size") << " rows)";
  return s.str();
}

/// Gathers the rows to rank 0 (plain MPI: the system is CSR in std::vectors).
DistributedSystem gather_to_root(const DistributedSystem& system, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int rows = static_cast<int>(system.rhs.size());
  const int entries = static_cast<int>(system.value.size());
  std::vector<int> row_counts(size), entry_counts(size), row_offsets(size, 0),
      entry_offsets(size, 0);
  MPI_Gather(&rows, 1, MPI_INT, row_counts.data(), 1, MPI_INT, 0, comm);
  MPI_Gather(&entries, 1, MPI_INT, entry_counts.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < size; ++r) {
    row_offsets[r] = row_offsets[r - 1] + row_counts[r - 1];
    entry_offsets[r] = entry_offsets[r - 1] + entry_counts[r - 1];
  }
  DistributedSystem root;
  root.global_rows = system.global_rows;
  root.dofs_per_node = system.dofs_per_node;
  root.label = system.label;
  std::vector<long long> lengths(rows);
  for (int r = 0; r < rows; ++r)
    lengths[r] = static_cast<long long>(system.row_start[r + 1] - system.row_start[r]);
  std::vector<long long> all_lengths;
  if (rank == 0) {
    all_lengths.resize(system.global_rows);
    root.rhs.resize(system.global_rows);
    root.column = SolverArray<int>(std::size_t(entry_offsets[size - 1] + entry_counts[size - 1]));
    root.value = SolverArray<double>(root.column.size());
  }
  MPI_Gatherv(lengths.data(), rows, MPI_LONG_LONG, all_lengths.data(), row_counts.data(),
              row_offsets.data(), MPI_LONG_LONG, 0, comm);
  MPI_Gatherv(system.rhs.data(), rows, MPI_DOUBLE, root.rhs.data(), row_counts.data(),
              row_offsets.data(), MPI_DOUBLE, 0, comm);
  MPI_Gatherv(system.column.data(), entries, MPI_INT, root.column.data(), entry_counts.data(),
              entry_offsets.data(), MPI_INT, 0, comm);
  MPI_Gatherv(system.value.data(), entries, MPI_DOUBLE, root.value.data(), entry_counts.data(),
              entry_offsets.data(), MPI_DOUBLE, 0, comm);
  if (rank == 0) {
    root.row_start.assign(all_lengths.size() + 1, 0);
    for (std::size_t r = 0; r < all_lengths.size(); ++r)
      root.row_start[r + 1] = root.row_start[r] + std::size_t(all_lengths[r]);
  }
  return root;
}

}  // namespace

// Uninitialised: a pass over fresh memory costs its first touch on this machine.
template <class T>
SolverArray<T>::SolverArray(std::size_t size) : size_(size) {
  auto view = std::make_shared<typename ViewOf<T>::type>(
      Kokkos::view_alloc(Kokkos::WithoutInitializing, "solver array"), size);
  data_ = view->data();
  owner_ = std::move(view);
}
template class SolverArray<std::size_t>;
template class SolverArray<int>;
template class SolverArray<double>;

LinearSolveResult solve_distributed(DistributedSystem system, const SolverParameters& parameters,
                                    MPI_Comm mpi_comm, Timings& timings, const Reporter& reporter) {
  require_input(
      parameters.solver == "cg" || parameters.solver == "direct",
      "lem: \"Solver\" = \"" + parameters.solver + "\" is not known (expected cg or direct)");
  require_input(parameters.preconditioner == "muelu" || parameters.preconditioner == "jacobi" ||
                    parameters.preconditioner == "none",
                "lem: \"Preconditioner\" = \"" + parameters.preconditioner +
                    "\" is not known (expected muelu, jacobi or none)");
  require_input(parameters.tolerance > 0 && parameters.tolerance < 1,
                "lem: \"Tolerance\" = " + format(parameters.tolerance) + " (expected in (0, 1))");
  require_input(
      parameters.max_iterations > 0,
      "lem: \"Max iterations\" = " + std::to_string(parameters.max_iterations) + " (expected > 0)");

  int rank = 0, size = 1;
  MPI_Comm_rank(mpi_comm, &rank);
  MPI_Comm_size(mpi_comm, &size);

  // Optional XML: sublists "MueLu" and "Belos" override or extend the defaults.
  Teuchos::ParameterList xml_muelu, xml_belos;
  bool has_xml_muelu = false;
  if (!parameters.xml_file.empty()) {
    require_input(std::ifstream(parameters.xml_file).good(),
                  "lem: \"Solver XML file\" = \"" + parameters.xml_file + "\" cannot be read");
    RCP<Teuchos::ParameterList> xml;
    try {
      xml = Teuchos::getParametersFromXmlFile(parameters.xml_file);
    } catch (const std::exception& e) {
      throw InputError("lem: \"Solver XML file\" = \"" + parameters.xml_file +
                       "\" is not a Teuchos XML parameter list: " + e.what());
    }
    for (auto it = xml->begin(); it != xml->end(); ++it) {
      const std::string& name = xml->name(it);
      require_input((name == "MueLu" || name == "Belos") && xml->isSublist(name),
                    "lem: \"Solver XML file\" = \"" + parameters.xml_file + "\": entry \"" + name +
                        "\" is not known (expected the sublists MueLu and Belos)");
    }
    if (xml->isSublist("MueLu")) {
      xml_muelu = xml->sublist("MueLu");
      has_xml_muelu = true;
    }
    if (xml->isSublist("Belos")) xml_belos = xml->sublist("Belos");
  }

  // design.md pitfalls: Amesos2 KLU2 gives wrong solutions with several ranks here, so for a
  // direct solve the system goes to rank 0 and is factorised there alone; gathered here, while
  // its columns are still global (build_matrix makes them local).
  const bool direct_on_root = parameters.solver == "direct" && size > 1;
  DistributedSystem root;
  if (direct_on_root) root = gather_to_root(system, mpi_comm);

  LinearSolveResult result;
  ScopedTimer setup_timer(timings, system.label + ".setup");
  RCP<const Teuchos::Comm<int>> comm = rcp(new Teuchos::MpiComm<int>(mpi_comm));
  RCP<const Map> map = rcp(new Map(static_cast<Tpetra::global_size_t>(system.global_rows),
                                   static_cast<std::size_t>(system.rhs.size()), GO(0), comm));
  // One matrix: unscaled for the direct solve on rank 0, scaled in place for CG (below).
  ScopedTimer matrix_timer(timings, system.label + ".setup.matrix");
  RCP<Matrix> A = build_matrix(system, map);
  // The matrix owns its arrays from here on (they are freed with it).
  system.row_start = SolverArray<std::size_t>();
  system.column = SolverArray<int>();
  system.value = SolverArray<double>();
  matrix_timer.stop();
  timings.record_memory(system.label + ".setup.matrix");
  RCP<MV> b = to_vector(system.rhs, map);
  std::vector<double> b_norm(1);
  b->norm2(Teuchos::ArrayView<double>(b_norm));
  auto x = rcp(new MV(map, 1));  // zero
  // ‖b − K x‖ / ‖b‖ of the system as given (design.md pitfalls: not CG's own estimate). With
  // the scaling below, K x = D^{1/2} Ã ỹ, so b − K x = D^{1/2} (b̃ − Ã ỹ): the same residual
  // from the scaled matrix, without a second copy of K (0.6 GB at 2.5M DOF).
  RCP<Vector> scale;  // D^{-1/2} once A holds Ã, else null
  RCP<MV> y, bs;
  // The product of the true residual: Ã, or its node blocks once Ã is released (below).
  RCP<const OP> scaled_operator;
  auto true_residual = [&]() {
    MV r(map, 1);
    if (scale.is_null()) {
      A->apply(*x, r);
      r.update(1.0, *b, -1.0);
    } else {
      scaled_operator->apply(*y, r);
      r.update(1.0, *bs, -1.0);
      auto s = scale->getData();
      auto data = r.getDataNonConst(0);
      for (std::size_t i = 0; i < system.rhs.size(); ++i) data[i] /= s[i];
    }
    std::vector<double> r_norm(1);
    r.norm2(Teuchos::ArrayView<double>(r_norm));
    return r_norm[0] / b_norm[0];
  };

  if (b_norm[0] == 0) {
    // Zero load: the solution is zero, exactly; nothing to divide by.
    result.x.assign(system.rhs.size(), 0.0);
    result.solver_converged = true;
    result.description = "none (zero load: u = 0)";
    reporter.message("lem", "zero load: the solution is zero, no solve");
    return result;
  }

  if (direct_on_root) {
    setup_timer.stop();
    std::vector<double> x_root;
    std::string description;
    if (rank == 0) {
      LinearSolveResult r = solve_distributed(std::move(root), parameters, MPI_COMM_SELF, timings,
                                              Reporter(true, false));
      x_root = std::move(r.x);
      description = r.description + ", gathered to rank 0 of " + std::to_string(size);
    }
    ScopedTimer solve_timer(timings, system.label + ".solve");
    std::vector<int> counts(size), offsets(size, 0);
    const int rows = static_cast<int>(system.rhs.size());
    MPI_Gather(&rows, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, mpi_comm);
    for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    result.x.resize(rows);
    MPI_Scatterv(x_root.data(), counts.data(), offsets.data(), MPI_DOUBLE, result.x.data(), rows,
                 MPI_DOUBLE, 0, mpi_comm);
    int length = static_cast<int>(description.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, mpi_comm);
    description.resize(length);
    MPI_Bcast(description.data(), length, MPI_CHAR, 0, mpi_comm);
    result.description = description;
    result.solver_converged = true;
    x = to_vector(result.x, map);
    reporter.message("lem", "solver: " + result.description);
  } else {
    // Symmetric Jacobi scaling Ã = D^{-1/2} A D^{-1/2}, ỹ = D^{1/2} x, b̃ = D^{-1/2} b: the
    // translations [m] and rotations [rad] have stiffnesses of different units (N/m against
    // N·m/rad) and, across phases, of magnitudes 10^6 apart. Scaling makes the diagonal 1, so
    // the CG tolerance, MueLu's strength-of-connection drop test and its smoothers see
    // comparable numbers; it keeps the matrix symmetric (row scaling alone would not).
    RCP<Matrix> As = A;
    Vector diagonal(map);
    As->getLocalDiagCopy(diagonal);
    scale = rcp(new Vector(map));
    {
      auto d = diagonal.getData();
      auto s = scale->getDataNonConst();
      for (std::size_t i = 0; i < system.rhs.size(); ++i)
        s[i] = d[i] > 0 ? 1.0 / std::sqrt(d[i]) : 1.0;
    }
    As->leftScale(*scale);  // in place: A holds Ã from here on
    As->rightScale(*scale);
    scaled_operator = As;
    bs = rcp(new MV(map, 1));
    bs->elementWiseMultiply(1.0, *scale, *b, 0.0);
    y = rcp(new MV(map, 1));
    auto s = scale->getData();
    auto unscale = [&]() {  // x = D^{-1/2} ỹ
      x->elementWiseMultiply(1.0, *scale, *y, 0.0);
    };
    // The caller's candidate initial guesses (lem: the affine field of the prescribed
    // displacements, and those displacements alone): CG starts from the one of least energy
    // J(x) = ½xᵀKx − bᵀx, zero included, i.e. the one nearest the solution in the energy norm
    // that CG minimises (‖x* − x‖²_K = ‖x*‖²_K + 2 J(x)). The tolerance stays relative to ‖b‖.
    std::string start = "from zero";
    if (parameters.solver != "direct" && !system.initial_guesses.empty()) {
      double least_energy = 0;
      std::size_t chosen = system.initial_guesses.size();
      MV candidate(map, 1), product(map, 1);
      for (std::size_t g = 0; g < system.initial_guesses.size(); ++g) {
        const auto& guess = system.initial_guesses[g];
        if (guess.size() != system.rhs.size())
          throw std::logic_error("solve_distributed: an initial guess of the wrong size");
        auto data = candidate.getDataNonConst(0);
        for (std::size_t i = 0; i < guess.size(); ++i) data[i] = guess[i] / s[i];  // ỹ = D^{1/2} x
        As->apply(candidate, product);
        std::vector<double> curvature(1), work(1);
        candidate.dot(product, Teuchos::ArrayView<double>(curvature));
        candidate.dot(*bs, Teuchos::ArrayView<double>(work));
        const double energy = 0.5 * curvature[0] - work[0];
        if (energy < least_energy) {
          least_energy = energy;
          chosen = g;
          y->assign(candidate);
        }
      }
      if (chosen < system.initial_guesses.size()) {
        unscale();
        start = "from " + system.initial_guess_names.at(chosen) + " (true relative residual " +
                format(true_residual()) + ")";
      }
    }

    if (parameters.solver == "direct") {
      RCP<Amesos2::Solver<Matrix, MV>> direct;
      try {
        direct = Amesos2::create<Matrix, MV>("KLU2", As, y, bs);
        direct->symbolicFactorization();
        direct->numericFactorization();
      } catch (const std::exception& e) {
        throw NumericalError(
            std::string("lem: Amesos2 KLU2 factorisation failed (singular system?): ") + e.what());
      }
      result.description = "Amesos2 KLU2 direct on the Jacobi-scaled system";
      reporter.message("lem", "solver: " + result.description);
      setup_timer.stop();
      ScopedTimer solve_timer(timings, system.label + ".solve");
      direct->solve();
      unscale();
      result.solver_converged = true;
    } else {
      RCP<OP> preconditioner;
      std::string preconditioner_text;
      // CG's products on node blocks (lattice/detail/fine_level.h; 3 × 3 in 2D, 6 × 6 in 3D):
      // less memory traffic than Tpetra's scalar CSR (bench/README.md, "LEM size series"). The
      // true residual above is Tpetra's until the scalar matrix is freed below, then the
      // blocks' (their product is tested against the CSR rows', tests/lattice).
      RCP<OP> fine_blocks;
      RCP<OP> muelu_operator;  // MueLu's own, when its finest level runs on node blocks
      if (parameters.preconditioner == "muelu") {
        // The particle coarse space (ParticleCoarseSpace): one rank, a lattice with particles.
        const bool deflate =
            (parameters.particle_coarse_space == "on" ||
             (parameters.particle_coarse_space == "auto" && system.dofs_per_node == 6)) &&
            size == 1 && !system.node_particle.empty() &&
            *std::max_element(system.node_particle.begin(), system.node_particle.end()) >= 0;
        Teuchos::ParameterList muelu =
            muelu_parameters(system.dofs_per_node, size, !system.node_coordinates.empty(),
                             system.global_rows, deflate, has_xml_muelu ? &xml_muelu : nullptr);
        // Rigid-body modes of the scaled operator: Ã (D^{1/2} z) = D^{-1/2} A z ≈ 0 (MueLu's
        // near-nullspace, and the particle coarse space's modes on each particle).
        // One copy of them, MueLu's: the coarse space below reads it too.
        RCP<MV> nullspace;
        if (!system.near_nullspace.empty()) {
          nullspace = rcp(new MV(map, system.near_nullspace.size()));
          for (std::size_t m = 0; m < system.near_nullspace.size(); ++m) {
            auto data = nullspace->getDataNonConst(m);
            const std::vector<double>& mode = system.near_nullspace[m];
            for (std::size_t i = 0; i < mode.size(); ++i) data[i] = mode[i] / s[i];
          }
          system.near_nullspace = {};
          muelu.sublist("user data").set("Nullspace", nullspace);
        }
        if (!system.node_coordinates.empty() && muelu.get<bool>("repartition: enable")) {
          const std::size_t nodes = system.rhs.size() / system.dofs_per_node;
          auto node_map = rcp(
              new Map(static_cast<Tpetra::global_size_t>(system.global_rows / system.dofs_per_node),
                      nodes, GO(0), comm));
          auto coordinates = rcp(
              new Tpetra::MultiVector<double, LO, GO>(node_map, system.node_coordinates.size()));
          for (std::size_t d = 0; d < system.node_coordinates.size(); ++d) {
            auto data = coordinates->getDataNonConst(d);
            for (std::size_t i = 0; i < nodes; ++i) data[i] = system.node_coordinates[d][i];
          }
          muelu.sublist("user data").set("Coordinates", coordinates);
        }
        preconditioner_text = describe_muelu(muelu);
        ScopedTimer hierarchy_timer(timings, system.label + ".setup.multigrid");
        try {
          int levels = 0;
          preconditioner =
              create_muelu_preconditioner(As, muelu, parameters.muelu_reference_graph, levels);
          if (levels > 0)
            preconditioner_text += ", strength graphs built by forcechain (MueLu's classical rule)";
          // The blocks copy the scaled matrix, as MueLu has it.
          hierarchy_timer.stop();
          timings.record_memory(system.label + ".setup.multigrid");
          ScopedTimer blocks_timer(timings, system.label + ".setup.node_blocks");
          if (!parameters.muelu_fine_level)
            fine_blocks = make_node_block_operator(As, system.dofs_per_node);
          if (!fine_blocks.is_null()) {
            std::string why_not;
            RCP<OP> vcycle = make_node_block_vcycle(preconditioner, fine_blocks, muelu, why_not);
            if (!vcycle.is_null()) {
              muelu_operator = preconditioner;
              preconditioner = vcycle;
              preconditioner_text += ", finest level on " + std::to_string(system.dofs_per_node) +
                                     "x" + std::to_string(system.dofs_per_node) + " node blocks";
            } else {
              preconditioner_text += ", finest level MueLu's (" + why_not + ")";
            }
          }
          timings.record_memory(system.label + ".setup.node_blocks");
        } catch (const Teuchos::Exceptions::InvalidParameter& e) {
          throw InputError(
              std::string("lem: MueLu parameters (defaults and XML \"MueLu\" sublist): ") +
              e.what());
        }
        if (!muelu_operator.is_null()) {
          // Nothing reads the scalar CSR matrix again: CG, the V-cycle's finest level, the
          // particle coarse space and the true residual run on the node blocks (the same
          // products to rounding), the coarse levels on MueLu's own matrices. Freed here, before
          // the coarse space's W = A Z is built, it is a third of the solve's memory and the
          // peak is the matrix, the hierarchy and the blocks together.
          release_muelu_fine_level(muelu_operator);
          scaled_operator = fine_blocks;
          As = Teuchos::null;
          A = Teuchos::null;
        }
        if (deflate) {
          ScopedTimer coarse_timer(timings, system.label + ".setup.particle_coarse_space");
          std::shared_ptr<const ParticleCoarseSpace> coarse;
          std::vector<Teuchos::ArrayRCP<const double>> mode_data;
          std::vector<const double*> scaled_modes;
          for (std::size_t m = 0; !nullspace.is_null() && m < nullspace->getNumVectors(); ++m) {
            mode_data.push_back(nullspace->getData(m));
            scaled_modes.push_back(mode_data.back().getRawPtr());
          }
          if (const NodeBlockMatrix* blocks = node_block_matrix(fine_blocks);
              blocks && A.is_null()) {
            coarse = std::make_shared<const ParticleCoarseSpace>(system.node_particle, scaled_modes,
                                                                 *blocks);
          } else {
            const auto local = As->getLocalMatrixHost();
            coarse = std::make_shared<const ParticleCoarseSpace>(
                system.dofs_per_node, system.node_particle, scaled_modes, system.rhs.size(),
                local.graph.row_map.data(), local.graph.entries.data(), local.values.data());
          }
          preconditioner = rcp(new DeflatedPreconditioner(preconditioner, coarse));
          preconditioner_text += ", deflated by the particles' rigid motions (" +
                                 std::to_string(coarse->dimension()) + " modes of " +
                                 std::to_string(coarse->regions()) + " particles, exact)";
          coarse_timer.stop();
          timings.record_memory(system.label + ".setup.particle_coarse_space");
        }
      } else {
        preconditioner_text =
            "none beyond the symmetric Jacobi scaling (CG on D^-1/2 K D^-1/2 = Jacobi-PCG)";
      }

      Teuchos::ParameterList belos;
      belos.set("Convergence Tolerance", parameters.tolerance);
      belos.set("Maximum Iterations", parameters.max_iterations);
      belos.set("Implicit Residual Scaling", "Norm of RHS");
      belos.set("Verbosity", Belos::Errors + Belos::Warnings);
      belos.setParameters(xml_belos);
      const double belos_tolerance_requested = belos.get<double>("Convergence Tolerance");
      const int max_iterations = belos.get<int>("Maximum Iterations");

      std::ostringstream text;
      text << "Belos pseudo-block CG (tolerance " << parameters.tolerance
           << " on the true residual, at most " << max_iterations << " iterations, " << start
           << "), preconditioner " << preconditioner_text;
      result.description = text.str();
      reporter.message("lem", "solver: " + result.description);
      setup_timer.stop();

      ScopedTimer solve_timer(timings, system.label + ".solve");
      auto problem = rcp(new Belos::LinearProblem<Scalar, MV, OP>(
          fine_blocks.is_null() ? RCP<OP>(As) : fine_blocks, y, bs));
      // Belos 13.2's setProblem also applies a left preconditioner to the initial residual, a
      // V-cycle that pseudo-block CG never reads (it preconditions R itself). The
      // preconditioner is set after it, unless the residual scaling uses it.
      const bool scaling_reads_preconditioned_residual =
          belos.get<std::string>("Implicit Residual Scaling").find("Prec") != std::string::npos ||
          (belos.isParameter("Explicit Residual Scaling") &&
           belos.get<std::string>("Explicit Residual Scaling").find("Prec") != std::string::npos);
      // CG's own test runs on the scaled system; the target is the true residual of the
      // unscaled one. If they disagree, continue from the current iterate with a tighter
      // internal tolerance (a few passes at most).
      double belos_tolerance = belos_tolerance_requested;
      for (int pass = 0; pass < 4; ++pass) {
        problem->setLeftPrec(scaling_reads_preconditioned_residual ? preconditioner
                                                                   : Teuchos::null);
        problem->setProblem();
        if (preconditioner) problem->setLeftPrec(preconditioner);
        auto pass_parameters = rcp(new Teuchos::ParameterList(belos));
        pass_parameters->set("Convergence Tolerance", belos_tolerance);
        pass_parameters->set("Maximum Iterations", max_iterations - result.iterations);
        Belos::PseudoBlockCGSolMgr<Scalar, MV, OP> cg(problem, pass_parameters);
        Belos::ReturnType outcome;
        try {
          outcome = cg.solve();
        } catch (const std::exception& e) {
          throw NumericalError(std::string("lem: Belos CG failed after ") +
                               std::to_string(result.iterations) + " iterations: " + e.what());
        }
        result.iterations += cg.getNumIters();
        result.solver_converged = outcome == Belos::Converged;
        unscale();
        const double residual = true_residual();
        if (!(residual > parameters.tolerance) || !result.solver_converged ||
            result.iterations >= max_iterations || !std::isfinite(residual))
          break;
        belos_tolerance *= std::max(1e-3, 0.5 * parameters.tolerance / residual);
      }
      solve_timer.stop();
      timings.record_memory(system.label + ".solve");
    }
  }

  result.relative_residual = true_residual();
  if (result.x.empty()) {
    auto data = x->getData(0);
    result.x.assign(data.begin(), data.end());
  }
  return result;
}

}  // namespace detail
}  // namespace forcechain::lattice
