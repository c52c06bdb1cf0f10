// MdSystem's force evaluation (md_integrator.h): the pair loop — contacts gathered into the
// SIMD blocks of md_pair_block.h, or pair by pair through ContactModel::evaluate when a
// material has rolling resistance; serial, or threaded with per-particle sums in pair order —
// then the walls and the pair interactions; and the contacts and stress moment built on
// demand from the stored pair forces.
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <type_traits>

#include <omp.h>

#include "dem/md_integrator.h"
#include "dem/md_pair_block.h"

namespace forcechain::dem {

namespace {

// The pair loop's geometry, shared by the force loop and the contacts built from it later, so
// that both compute the same bits. Written component by component: Eigen's packet code for
// 3-vectors costs about twice the instructions.

/// branch = c_j + image_shift(image) − c_i.
template <int dim>
inline void pair_branch(const NeighbourPair<dim>& p, const Vec<dim>& xi, const Vec<dim>& xj,
                        const Vec<dim>& length, double offset, Vec<dim>& branch) {
  for (int d = 0; d < dim; ++d) {
    double shift = p.image[d] * length[d];
    if (d == 0) shift += p.image[1] * offset;
    branch[d] = xj[d] + shift - xi[d];
  }
}

/// The translations of the periodic images with counts in {−1, 0, 1} per axis, tabulated once
/// per force evaluation: the pair loop's branch without int-to-double conversions or a branch
/// on whether the pair crosses the cell (a quarter of the pairs in a small periodic cell).
template <int dim>
struct ImageShifts {
  static constexpr int count = dim == 2 ? 9 : 27;
  Vec<dim> shift[count];
  ImageShifts(const Vec<dim>& length, double offset) {
    for (int code = 0; code < count; ++code) {
      int rest = code;
      std::array<int, dim> image;
      for (int d = 0; d < dim; ++d) {
        image[d] = rest % 3 - 1;
        rest /= 3;
      }
      for (int d = 0; d < dim; ++d) {
        shift[code][d] = image[d] * length[d];
        if (d == 0) shift[code][d] += image[1] * offset;
      }
    }
  }
  /// The same bits as pair_branch.
  void branch(const NeighbourPair<dim>& p, const Vec<dim>& xi, const Vec<dim>& xj,
              const Vec<dim>& length, double offset, Vec<dim>& out) const {
    unsigned code = 0, far = 0, scale = 1;
    for (int d = 0; d < dim; ++d) {
      const unsigned u = static_cast<unsigned>(p.image[d] + 1);
      far |= u;
      code += u * scale;
      scale *= 3;
    }
    if (far > 2) {  // an image beyond the next cell (a cell thinner than the cut-off)
      pair_branch<dim>(p, xi, xj, length, offset, out);
      return;
    }
    for (int d = 0; d < dim; ++d) out[d] = xj[d] + shift[code][d] - xi[d];
  }
};

/// pair_geometry's normal, overlap and levers from the branch (|branch|² = distance_squared).
template <int dim>
inline void pair_frame(const Vec<dim>& branch, double distance_squared, double ri, double rj,
                       ContactGeometry<dim>& g) {
  const double distance = std::sqrt(distance_squared);
  if (!(distance > 0)) detail::reject_centre_distance(distance);
  const double inverse_distance = 1 / distance;
  for (int d = 0; d < dim; ++d) g.normal[d] = branch[d] * inverse_distance;
  g.overlap = ri + rj - distance;
  const double arm_i = ri - 0.5 * g.overlap;
  for (int d = 0; d < dim; ++d) {
    g.lever_i[d] = arm_i * g.normal[d];
    g.lever_j[d] = g.lever_i[d] - branch[d];
  }
}

/// `visit(k, pair, branch, frame)` for each listed pair k that the last force loop found in
/// contact, with its branch and frame at the current positions (the contacts and the energy
/// ledger, after the force loop).
template <int dim, class Visit>
void visit_contacts(const std::vector<NeighbourPair<dim>>& pairs, const std::vector<char>& contact,
                    const ParticleState<dim>& s, const Vec<dim>& length, double offset,
                    Visit&& visit) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!contact[k]) continue;
    const NeighbourPair<dim>& p = pairs[k];
    Vec<dim> branch;
    pair_branch<dim>(p, s.position[p.i], s.position[p.j], length, offset, branch);
    ContactGeometry<dim> g;
    pair_frame<dim>(branch, detail::dot<dim>(branch, branch), s.radius[p.i], s.radius[p.j], g);
    visit(k, p, branch, g);
  }
}

/// A pair of materials' coefficients as the SIMD block reads them.
inline detail::BlockCoefficients pair_coefficients(const ContactModel& model,
                                                   const detail::BlockLaw& law) {
  const PairParameters& c = model.parameters();
  return {law.hertz ? c.effective_youngs_modulus : c.normal_stiffness,
          law.hertz ? c.effective_shear_modulus : c.tangential_stiffness, c.friction,
          model.damping_ratio()};
}

}  // namespace

template <int dim>
void MdSystem<dim>::compute_forces(double dt, bool record) {
  auto& s = particles_;
  const std::size_t n = s.size();
  update_neighbours();
  update_suspended();
  for (std::size_t i = 0; i < n; ++i) {
    s.force[i] = s.mass[i] * parameters_.gravity;
    s.torque[i].setZero();
  }
  const bool ledger = ledger_on_ && dt > 0;
  step_slip_work_ = 0;
  wall_flows_.clear();
  compute_pair_forces(dt, record);
  contacts_current_ = false;
  contacts_recorded_ = record;

  Mat<dim> moment_sum = Mat<dim>::Zero();
  const Mat<dim>& L = cell_.velocity_gradient();
  const bool deforming = cell_.deforming();
  wall_contact_force_sum_ = 0;
  wall_contact_count_ = 0;
  const Vec<dim> middle = cell_.middle();
  auto& walls = cell_.walls();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    auto& wall = walls[w];
    wall.force.setZero();
    wall.contacts = 0;
    const Vec<dim> into_wall = -wall.normal;  // n from the particle to the wall
    const bool clamps = !s.clamp.empty();
    for (std::size_t i = 0; i < n; ++i) {
      // A particle clamped to this wall straddles it: held, not touching.
      if (wall.distance(s.position[i]) >= s.radius[i] ||
          (clamps && s.clamp[i] == static_cast<int>(w))) {
        wall_history_[w][i] = ContactHistory<dim>();
        continue;
      }
      const Vec<dim> velocity_i =
          deforming ? Vec<dim>(s.velocity[i] + L * (s.position[i] - middle)) : s.velocity[i];
      const ContactGeometry<dim> g =
          wall_geometry<dim>(s.position[i], s.radius[i], velocity_i, s.angular_velocity[i],
                             s.mass[i], wall.point, into_wall, wall.velocity, dt);
      const ContactModel& model = wall_model(s.material[i], wall.material);
      ContactHistory<dim>& history = wall_history_[w][i];
      const ContactForce<dim> f = model.evaluate(g, history.tangential, &history.rolling,
                                                 ledger ? &step_slip_work_ : nullptr);
      const Vec<dim> fi = f.force_on_i(g.normal);
      if (ledger)
        wall_flows_.push_back(
            {static_cast<int>(w), static_cast<int>(i),
             f.normal_force - model.elastic_normal_force(g.overlap, g.effective_radius), g.normal,
             g.lever_i, fi});
      s.force[i] += fi;
      s.torque[i] += moment<dim>(g.lever_i, fi) + f.rolling_moment;
      wall.force -= fi;
      // Love–Weber: the rigid wall's traction acts on its plane, the boundary of the volume
      // the stress is averaged over (MdSample), so the branch runs from the centre to the
      // plane, (R − δ) n, not to the middle of the overlap: then at equilibrium the stress is
      // the walls' tractions over the volume exactly (tests/dem/test_md_protocols.cpp).
      const Vec<dim> to_plane = (s.radius[i] - g.overlap) * g.normal;
      moment_sum.noalias() += fi * to_plane.transpose();
      ++wall.contacts;
      wall_contact_force_sum_ += fi.norm();
      ++wall_contact_count_;
    }
  }
  if (!interactions_.empty()) {
    const MdView<dim> view{
        s.position, s.velocity,  s.angular_velocity,          s.radius,
        s.mass,     cell_.box(), cell_.lees_edwards_offset(), cell_.velocity_gradient(),
        dt};
    for (auto& x : interactions_) moment_sum += x->add_forces(view, s.force, s.torque);
  }
  // Platen particles: their wall takes the force along its normal and the torque (they move
  // with it and do not rotate). Counted with the wall contacts for the unbalanced-force ratio.
  if (!s.clamp.empty())
    cell_.take_clamped_loads(s, moment_sum, wall_contact_force_sum_, wall_contact_count_);
  other_stress_moment_ = moment_sum;
}

template <int dim>
void MdSystem<dim>::compute_pair_forces(double dt, bool record) {
  auto& s = particles_;
  const auto& pairs = list_.pairs();
  const std::size_t np = pairs.size();
  if (history_set_.size() != np) history_set_.assign(np, 1);
  pair_contact_.resize(np);
  pair_force_.resize(np);
  if (rolling_history_.size() != (rolling_ ? np : 0))
    rolling_history_.assign(rolling_ ? np : 0, RollingHistory<dim>());
  pair_rolling_moment_.resize(rolling_ ? np : 0);
  const bool rolling = rolling_;
  const Mat<dim>& L = cell_.velocity_gradient();
  const bool deforming = cell_.deforming();
  const Vec<dim> length = cell_.box().extent();
  const int nm = materials_.materials();
  const ContactModel* single_model = nm == 1 ? &pair_models_[0] : nullptr;
  const double offset = cell_.lees_edwards_offset();

  // One pair: false when it is not a contact; otherwise the force on i and the torques on i
  // (added) and j (subtracted), the pair's history and stored force updated.
  const auto evaluate = [&](std::size_t k, Vec<dim> & fi, AngularVec<dim> & ti,
                            AngularVec<dim> & tj, double* slip_work) __attribute__((always_inline))
                            ->bool {
    const auto& p = pairs[k];
    const int i = p.i, j = p.j;
    Vec<dim> branch;
    pair_branch<dim>(p, s.position[i], s.position[j], length, offset, branch);
    const double distance_squared = detail::dot<dim>(branch, branch);
    const double ri = s.radius[i], rj = s.radius[j];
    const double reach = ri + rj;
    if (distance_squared >= reach * reach || suspended_[k]) {
      if (history_set_[k]) {
        history_[k] = TangentialHistory<dim>();  // open: the history is dropped
        if (rolling) rolling_history_[k] = RollingHistory<dim>();
        history_set_[k] = 0;
      }
      pair_contact_[k] = 0;
      return false;
    }
    history_set_[k] = 1;
    pair_contact_[k] = 1;
    const double distance = std::sqrt(distance_squared);
    if (!(distance > 0)) detail::reject_centre_distance(distance);
    const double inverse_distance = 1 / distance;
    const double overlap = reach - distance;
    // Levers r_i = a_i n and r_j = −a_j n to the middle of the overlap.
    const double arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
    const double mi = s.mass[i], mj = s.mass[j];
    const ContactModel& model =
        single_model ? *single_model : pair_models_[s.material[i] * nm + s.material[j]];
    const AngularVec<dim>& wi = s.angular_velocity[i];
    const AngularVec<dim>& wj = s.angular_velocity[j];
    const Vec<dim>& vi = s.velocity[i];
    const Vec<dim>& vj = s.velocity[j];
    ContactForce<dim> f;
    if (!rolling) {
      ContactKinematics<dim> c;
      for (int d = 0; d < dim; ++d) c.normal[d] = branch[d] * inverse_distance;
      c.overlap = overlap;
      // ω_i × r_i − ω_j × r_j = (a_i ω_i + a_j ω_j) × n.
      AngularVec<dim> w;
      for (int d = 0; d < angular_dim<dim>; ++d) w[d] = arm_i * wi[d] + arm_j * wj[d];
      const Vec<dim> spin = cross<dim>(w, c.normal);
      for (int d = 0; d < dim; ++d) c.relative_velocity[d] = vi[d] - vj[d] + spin[d];
      if (deforming) {
        const Vec<dim> affine = L * branch;
        for (int d = 0; d < dim; ++d) c.relative_velocity[d] -= affine[d];
      }
      c.spin_angle = 0;
      if constexpr (dim == 3)
        c.spin_angle = 0.5 * dt *
                       ((wi[0] + wj[0]) * c.normal[0] + (wi[1] + wj[1]) * c.normal[1] +
                        (wi[2] + wj[2]) * c.normal[2]);
      c.effective_radius = ri * rj / reach;
      c.effective_mass = mi * mj / (mi + mj);
      c.dt = dt;
      f = model.evaluate(c, history_[k], slip_work);
      for (int d = 0; d < dim; ++d) fi[d] = f.tangential_force[d] - f.normal_force * c.normal[d];
      // r_i × f = a_i (n × f), r_j × f = −a_j (n × f).
      const AngularVec<dim> nf = moment<dim>(c.normal, fi);
      for (int d = 0; d < angular_dim<dim>; ++d) {
        ti[d] = arm_i * nf[d];
        tj[d] = -arm_j * nf[d];
      }
    } else {
      ContactGeometry<dim> g;
      pair_frame<dim>(branch, distance_squared, ri, rj, g);
      const Vec<dim> spin_i = cross<dim>(wi, g.lever_i), spin_j = cross<dim>(wj, g.lever_j);
      for (int d = 0; d < dim; ++d)
        g.relative_velocity[d] = vi[d] + spin_i[d] - (vj[d] + spin_j[d]);
      if (deforming) {
        const Vec<dim> affine = L * branch;
        for (int d = 0; d < dim; ++d) g.relative_velocity[d] -= affine[d];
      }
      for (int d = 0; d < angular_dim<dim>; ++d) {
        g.relative_angular_velocity[d] = wi[d] - wj[d];
        g.mean_angular_velocity[d] = 0.5 * (wi[d] + wj[d]);
      }
      g.radius_i = ri;
      g.radius_j = rj;
      g.effective_radius = ri * rj / reach;
      g.effective_mass = mi * mj / (mi + mj);
      g.dt = dt;
      f = model.evaluate(g, history_[k], &rolling_history_[k], slip_work);
      if (record) pair_rolling_moment_[k] = f.rolling_moment;
      // Levers and the rolling moment on both.
      for (int d = 0; d < dim; ++d) fi[d] = f.tangential_force[d] - f.normal_force * g.normal[d];
      ti = moment<dim>(g.lever_i, fi) + f.rolling_moment;
      tj = moment<dim>(g.lever_j, fi) + f.rolling_moment;
    }
    if (record) pair_force_[k] = {f.normal_force, f.tangential_force};
    return true;
  };

  // Pairs [begin, end) through `sink(k, f_i, τ_i, τ_j)` for each contact k, in pair order.
  // Without rolling resistance the contacts go through the SIMD block (md_pair_block.h),
  // lanes it cannot take through `evaluate`; with it, every pair through `evaluate`.
  detail::BlockLaw block_law;
  block_law.hertz = parameters_.normal_law == NormalLawKind::hertz_mindlin;
  block_law.normal_damping_rate = parameters_.normal_damping_rate;
  block_law.tangential_damping_rate = parameters_.tangential_damping_rate;
  block_law.dt = dt;
  block_law.deforming = deforming;
  block_law.velocity_gradient.topLeftCorner<dim, dim>() = L;
  const ImageShifts<dim> shifts(length, offset);
  // What the block gathers of each particle, in one place (two cache lines instead of five
  // arrays per neighbour).
  const std::size_t n = s.size();
  if (!rolling) {
    packed_.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      PackedParticle& c = packed_[q];
      c.position = s.position[q];
      c.velocity = s.velocity[q];
      c.angular_velocity = s.angular_velocity[q];
      c.radius = s.radius[q];
      c.mass = s.mass[q];
    }
  }
  const PackedParticle* const packed = packed_.data();
  // Software prefetching pays once the particles no longer fit in the cache (bench/README:
  // 216 000 particles 20 % faster, 8000 particles 13 % slower with it).
  const bool prefetch = n >= parameters_.prefetch_particles;
  constexpr std::size_t prefetch_distance = 16;  // pairs ahead (8–32 measured alike)
  // The gather with and without prefetching as two instantiations: a run-time test in the
  // loop alone made the small systems 13 % slower.
  // With the ledger (a compile-time choice, as prefetching: the loop without it is the plain
  // one), the slip work of the contacts is added to *slip_work.
  const auto run_pairs_as = [&](auto prefetch_tag, auto ledger_tag, std::size_t begin,
                                std::size_t end, auto&& sink, double* slip_work) {
    constexpr bool prefetching = decltype(prefetch_tag)::value;
    constexpr bool ledger = decltype(ledger_tag)::value;
    if constexpr (!ledger) slip_work = nullptr;
    if (rolling) {
      for (std::size_t k = begin; k < end; ++k) {
        Vec<dim> fi;
        AngularVec<dim> ti, tj;
        if (evaluate(k, fi, ti, tj, slip_work)) sink(k, fi, ti, tj);
      }
      return;
    }
    using Block = detail::PairBlock<dim>;
    Block block{};
    alignas(64) double lane_slip_work[ledger ? Block::lanes : 1];  // the ledger's only
    std::size_t lane_pair[Block::lanes];
    if (single_model) block.set_coefficients(pair_coefficients(*single_model, block_law));
    std::size_t k = begin;
    while (k < end) {
      int count = 0;
      // Gather the contacts into the lanes, in pair order; open pairs drop their history here.
      // (A branch-free gather, every pair written to the next lane and kept only by contacts,
      // measured 12 % slower.)
      for (; k < end && count < Block::lanes; ++k) {
        const auto& p = pairs[k];
        const int i = p.i, j = p.j;
        if (prefetching && k + prefetch_distance < end) {
          // What a pair further on reads and writes at random: its far particle's packed
          // state, force and torque (and its history, in pair order but large).
          const int ahead = pairs[k + prefetch_distance].j;
          __builtin_prefetch(&packed[ahead]);
          __builtin_prefetch(&history_[k + prefetch_distance]);
          __builtin_prefetch(&s.force[ahead], 1);
          __builtin_prefetch(&s.torque[ahead], 1);
        }
        const PackedParticle& a = packed[i];
        const PackedParticle& b = packed[j];
        Vec<dim> branch;
        shifts.branch(p, a.position, b.position, length, offset, branch);
        const double distance_squared = detail::dot<dim>(branch, branch);
        const double ri = a.radius, rj = b.radius;
        const double reach = ri + rj;
        char contact = distance_squared < reach * reach;
        if (any_suspended_) contact &= !suspended_[k];
        pair_contact_[k] = contact;
        if (!contact) {
          if (history_set_[k]) {
            history_[k] = TangentialHistory<dim>();
            history_set_[k] = 0;
          }
          continue;
        }
        if (!(distance_squared > 0)) detail::reject_centre_distance(std::sqrt(distance_squared));
        const int l = count++;
        lane_pair[l] = k;
        const TangentialHistory<dim>& h = history_[k];
        for (int d = 0; d < dim; ++d) {
          block.branch[d][l] = branch[d];
          block.dv[d][l] = a.velocity[d] - b.velocity[d];
          block.spring[d][l] = h.spring[d];
          block.old_normal[d][l] = h.normal[d];
        }
        for (int d = 0; d < angular_dim<dim>; ++d) {
          block.wi[d][l] = a.angular_velocity[d];
          block.wj[d][l] = b.angular_velocity[d];
        }
        block.ri[l] = ri;
        block.rj[l] = rj;
        block.mi[l] = a.mass;
        block.mj[l] = b.mass;
        if (!single_model)
          block.set_coefficients(
              l, pair_coefficients(pair_models_[s.material[i] * nm + s.material[j]], block_law));
      }
      if (count == 0) continue;
      block.pad(count);
      if constexpr (ledger)
        block.compute(block_law, lane_slip_work);
      else
        block.compute(block_law);
      // Scatter, in pair order.
      for (int l = 0; l < count; ++l) {
        const std::size_t q = lane_pair[l];
        Vec<dim> fi;
        AngularVec<dim> ti, tj;
        if (block.fallback[l] != 0) {
          // A contact: evaluate sets the flags and the history.
          if (evaluate(q, fi, ti, tj, slip_work)) sink(q, fi, ti, tj);
          continue;
        }
        if constexpr (ledger) *slip_work += lane_slip_work[l];
        history_set_[q] = 1;
        TangentialHistory<dim>& h = history_[q];
        for (int d = 0; d < dim; ++d) {
          h.spring[d] = block.new_spring[d][l];
          h.normal[d] = block.normal[d][l];
          fi[d] = block.force_i[d][l];
        }
        if (record) {
          PairForce& stored = pair_force_[q];
          stored.normal_force = block.normal_force[l];
          for (int d = 0; d < dim; ++d) stored.tangential_force[d] = block.tangential_force[d][l];
        }
        h.sliding = block.sliding[l] != 0;
        for (int d = 0; d < angular_dim<dim>; ++d) {
          ti[d] = block.torque_i[d][l];
          tj[d] = block.torque_j[d][l];
        }
        sink(q, fi, ti, tj);
      }
    }
  };

  const auto run_pairs = [&](std::size_t begin, std::size_t end, auto&& sink, double* slip_work) {
    if (slip_work) {
      run_pairs_as(std::false_type{}, std::true_type{}, begin, end, sink, slip_work);
    } else if (prefetch) {
      run_pairs_as(std::true_type{}, std::false_type{}, begin, end, sink, slip_work);
    } else {
      run_pairs_as(std::false_type{}, std::false_type{}, begin, end, sink, slip_work);
    }
  };
  const bool ledger = ledger_on_ && dt > 0;

  const int threads = omp_get_max_threads();
  if (threads <= 1 || np < parameters_.threaded_pairs || omp_in_parallel()) {
    run_pairs(
        0, np,
        [&](std::size_t k, const Vec<dim>& fi, const AngularVec<dim>& ti,
            const AngularVec<dim>& tj) {
          const int i = pairs[k].i, j = pairs[k].j;
          for (int d = 0; d < dim; ++d) {
            s.force[i][d] += fi[d];
            s.force[j][d] -= fi[d];
          }
          for (int d = 0; d < angular_dim<dim>; ++d) {
            s.torque[i][d] += ti[d];
            s.torque[j][d] -= tj[d];
          }
        },
        ledger ? &step_slip_work_ : nullptr);
    return;
  }

  // Threaded: one contiguous range of pairs per thread. A particle's forces are added in place
  // by the first range that touches it; a later range defers its contributions to such a
  // particle and they are added after the ranges ran, range by range, in pair order. Every
  // particle thus sums its contributions in pair order, as the serial loop does, and the
  // results do not depend on the thread count. With the particles in a spatial order only the
  // particles near the ranges' seams are shared (bench/README: 2 threads at 216 000 spheres).
  const long team = std::min<long>(threads, static_cast<long>(np));
  const long count = static_cast<long>(np);
  const auto range_begin = [&](long rank) { return count * rank / team; };
  if (ranges_builds_ != list_.builds() || ranges_team_ != team || ranges_pairs_ != np ||
      first_range_.size() != n) {
    first_range_.assign(n, -1);
    for (long rank = 0; rank < team; ++rank)
      for (long k = range_begin(rank); k < range_begin(rank + 1); ++k)
        for (const int q : {pairs[k].i, pairs[k].j})
          if (first_range_[q] < 0) first_range_[q] = static_cast<int>(rank);
    ranges_builds_ = list_.builds();
    ranges_team_ = team;
    ranges_pairs_ = np;
  }
  deferred_.resize(team);
  range_slip_work_.assign(team, 0.0);
  std::exception_ptr failure;  // an exception must not leave the parallel region
#pragma omp parallel num_threads(team)
  {
    // A team smaller than asked for takes the ranges in turn.
    for (long rank = omp_get_thread_num(); rank < team; rank += omp_get_num_threads()) {
      std::vector<DeferredLoad>& deferred = deferred_[rank];
      deferred.clear();
      try {
        run_pairs(
            range_begin(rank), range_begin(rank + 1),
            [&](std::size_t k, const Vec<dim>& fi, const AngularVec<dim>& ti,
                const AngularVec<dim>& tj) {
              const int i = pairs[k].i, j = pairs[k].j;
              if (first_range_[i] == rank) {
                for (int d = 0; d < dim; ++d) s.force[i][d] += fi[d];
                for (int d = 0; d < angular_dim<dim>; ++d) s.torque[i][d] += ti[d];
              } else {
                deferred.push_back({i, fi, ti});
              }
              // a − x and a + (−x) are the same number: deferring j's negated loads
              // keeps the serial sums.
              if (first_range_[j] == rank) {
                for (int d = 0; d < dim; ++d) s.force[j][d] -= fi[d];
                for (int d = 0; d < angular_dim<dim>; ++d) s.torque[j][d] -= tj[d];
              } else {
                deferred.push_back({j, -fi, -tj});
              }
            },
            ledger ? &range_slip_work_[rank] : nullptr);
      } catch (...) {
#pragma omp critical(forcechain_md_failure)
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  for (long rank = 0; rank < team; ++rank) step_slip_work_ += range_slip_work_[rank];
  for (long rank = 1; rank < team; ++rank)
    for (const DeferredLoad& load : deferred_[rank]) {
      for (int d = 0; d < dim; ++d) s.force[load.particle][d] += load.force[d];
      for (int d = 0; d < angular_dim<dim>; ++d) s.torque[load.particle][d] += load.torque[d];
    }
}

template <int dim>
void MdSystem<dim>::update_contacts() const {
  if (contacts_current_) return;
  if (!contacts_recorded_)
    throw std::logic_error(
        "md: contacts asked for after a step that did not record them (step(false))");
  const auto& s = particles_;
  const auto& pairs = list_.pairs();
  const Vec<dim> length = cell_.box().extent();
  contacts_.clear();
  Mat<dim> moment_sum = Mat<dim>::Zero();
  visit_contacts<dim>(
      pairs, pair_contact_, s, length, cell_.lees_edwards_offset(),
      [&](std::size_t k, const NeighbourPair<dim>& p, const Vec<dim>& branch,
          const ContactGeometry<dim>& g) {
        const PairForce& stored = pair_force_[k];
        ContactForce<dim> f;
        f.normal_force = stored.normal_force;
        f.tangential_force = stored.tangential_force;
        if (rolling_) f.rolling_moment = pair_rolling_moment_[k];
        Vec<dim> fi;
        for (int d = 0; d < dim; ++d) fi[d] = f.tangential_force[d] - f.normal_force * g.normal[d];
        for (int b = 0; b < dim; ++b)
          for (int a = 0; a < dim; ++a) moment_sum(a, b) += fi[a] * branch[b];
        contacts_.push_back({p.i, p.j, Vec<dim>(s.position[p.i] + g.lever_i), g.normal, branch, f});
      });
  stress_moment_ = moment_sum + other_stress_moment_;
  contacts_current_ = true;
}

template <int dim>
void MdSystem<dim>::account_energy() {
  // The step's forces with the velocities after its second kick (EnergyLedger).
  const auto& s = particles_;
  const auto& pairs = list_.pairs();
  const Vec<dim> length = cell_.box().extent();
  const Mat<dim>& L = cell_.velocity_gradient();
  const bool deforming = cell_.deforming();
  double damping = 0, work = 0;
  visit_contacts<dim>(
      pairs, pair_contact_, s, length, cell_.lees_edwards_offset(),
      [&](std::size_t k, const NeighbourPair<dim>& p, const Vec<dim>& branch,
          const ContactGeometry<dim>& g) {
        Vec<dim> relative = s.velocity[p.i] + cross<dim>(s.angular_velocity[p.i], g.lever_i) -
                            s.velocity[p.j] - cross<dim>(s.angular_velocity[p.j], g.lever_j);
        const PairForce& stored = pair_force_[k];
        const double radius = s.radius[p.i] * s.radius[p.j] / (s.radius[p.i] + s.radius[p.j]);
        const double elastic =
            pair_model(s.material[p.i], s.material[p.j]).elastic_normal_force(g.overlap, radius);
        if (deforming) {
          const Vec<dim> affine = L * branch;
          relative -= affine;
          const Vec<dim> fi = stored.tangential_force - stored.normal_force * g.normal;
          work += fi.dot(affine);
        }
        damping += (stored.normal_force - elastic) * relative.dot(g.normal);
      });
  const Vec<dim> middle = cell_.middle();
  const auto& walls = cell_.walls();
  for (const WallContactFlow& c : wall_flows_) {
    const std::size_t i = static_cast<std::size_t>(c.particle);
    Vec<dim> velocity = s.velocity[i] + cross<dim>(s.angular_velocity[i], c.lever) -
                        walls[static_cast<std::size_t>(c.wall)].velocity;
    if (deforming) {
      const Vec<dim> affine = L * (s.position[i] - middle);
      velocity += affine;
      work -= c.force.dot(affine);
    }
    damping += c.damping_force * velocity.dot(c.normal);
  }
  for (const auto& wall : walls) work -= wall.force.dot(wall.velocity);
  ledger_.boundary_work += dt_ * work;
  ledger_.normal_damping += dt_ * damping;
  ledger_.friction += step_slip_work_;
  ++ledger_.steps;
}

template void MdSystem<2>::account_energy();
template void MdSystem<3>::account_energy();
template void MdSystem<2>::compute_forces(double, bool);
template void MdSystem<3>::compute_forces(double, bool);
template void MdSystem<2>::compute_pair_forces(double, bool);
template void MdSystem<3>::compute_pair_forces(double, bool);
template void MdSystem<2>::update_contacts() const;
template void MdSystem<3>::update_contacts() const;

}  // namespace forcechain::dem
