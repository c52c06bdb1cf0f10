#include "dem/cd_delassus.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/errors.h"
#include "dem/contact_geometry.h"  // cross, moment

namespace forcechain::dem {

namespace {

/// S(l): P ↦ l × P, the angular impulse of an impulse P at lever l (1 × 2 in 2D, [l]× in
/// 3D). The velocity that an angular velocity change Δω gives the point at l is Δω × l =
/// S(l)ᵀ Δω, so a particle's part of W between contacts c and d is
/// s_c s_d F_c (m⁻¹ 1 + I⁻¹ S(l_c)ᵀ S(l_d)) F_dᵀ (s = +1 on the j side, −1 on the i side).
template <int dim>
Eigen::Matrix<double, angular_dim<dim>, dim> lever_operator(const Vec<dim>& l) {
  Eigen::Matrix<double, angular_dim<dim>, dim> s;
  if constexpr (dim == 2) {
    s << -l(1), l(0);
  } else {
    s << 0, -l(2), l(1), l(2), 0, -l(0), -l(1), l(0), 0;
  }
  return s;
}

/// One side of a contact seen from the particle: H_cb M_b^{-1/2}, so that the particle's
/// part of W_cd is the product of contact c's and d's.
template <int dim>
struct ContactSide {
  int contact;
  Eigen::Matrix<double, dim, dim> translation;            // s F √(1/m)
  Eigen::Matrix<double, dim, angular_dim<dim>> rotation;  // s F S(l)ᵀ √(1/I)
};

template <int dim>
void check_contact(const CdContact<dim>& c, std::size_t index, std::size_t bodies) {
  const auto name = [&] { return "contact " + std::to_string(index); };
  require_input(c.i >= 0 && static_cast<std::size_t>(c.i) < bodies,
                name() + ": particle i = " + std::to_string(c.i) + "; expected 0 to " +
                    std::to_string(bodies) + " - 1");
  require_input(
      c.j == kObstacle || (c.j >= 0 && static_cast<std::size_t>(c.j) < bodies && c.j != c.i),
      name() + ": particle j = " + std::to_string(c.j) +
          "; expected another particle index or kObstacle (-1)");
  const double orthonormality =
      (c.frame * c.frame.transpose() - Mat<dim>::Identity()).cwiseAbs().maxCoeff();
  require_input(orthonormality <= 1e-9, name() + ": frame deviates from orthonormal by " +
                                            figure(orthonormality) + "; expected at most 1e-9");
  require_input(c.lever_i.allFinite() && (c.j == kObstacle || c.lever_j.allFinite()),
                name() + ": a lever arm is not finite");
}

}  // namespace

template <int dim>
BodyMobility ball_mobility(double mass, double radius) {
  require_input(std::isfinite(mass) && mass > 0,
                "particle mass = " + figure(mass) + "; expected a finite mass > 0");
  require_input(std::isfinite(radius) && radius > 0,
                "particle radius = " + figure(radius) + "; expected a finite radius > 0");
  const double inertia = (dim == 2 ? 0.5 : 0.4) * mass * radius * radius;
  return BodyMobility{1 / mass, 1 / inertia};
}

template <int dim>
Mat<dim> contact_frame(const Vec<dim>& n) {
  Mat<dim> frame;
  if constexpr (dim == 2) {
    frame << n(0), n(1), -n(1), n(0);
  } else {
    const double sign = std::copysign(1.0, n(2));
    const double a = -1 / (sign + n(2));
    const double b = n(0) * n(1) * a;
    frame.row(0) = n.transpose();
    frame.row(1) << 1 + sign * n(0) * n(0) * a, sign * b, -sign * n(0);
    frame.row(2) << b, sign + n(1) * n(1) * a, -n(1);
  }
  return frame;
}

template <int dim>
CdContact<dim> particle_contact(int i, int j, const Vec<dim>& point, const Vec<dim>& normal,
                                const Vec<dim>& center_i, const Vec<dim>& center_j) {
  CdContact<dim> c;
  c.i = i;
  c.j = j;
  c.frame = contact_frame<dim>(normal);
  c.lever_i = point - center_i;
  c.lever_j = point - center_j;
  return c;
}

template <int dim>
CdContact<dim> obstacle_contact(int i, const Vec<dim>& point, const Vec<dim>& normal,
                                const Vec<dim>& center_i) {
  CdContact<dim> c;
  c.i = i;
  c.j = kObstacle;
  c.frame = contact_frame<dim>(normal);
  c.lever_i = point - center_i;
  return c;
}

template <int dim>
DelassusMatrix<dim> delassus_operator(const std::vector<CdContact<dim>>& contacts,
                                      const std::vector<BodyMobility>& bodies) {
  using Block = Mat<dim>;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    require_input(std::isfinite(bodies[b].inverse_mass) && bodies[b].inverse_mass >= 0 &&
                      std::isfinite(bodies[b].inverse_inertia) && bodies[b].inverse_inertia >= 0,
                  "particle " + std::to_string(b) + ": inverse mass " +
                      figure(bodies[b].inverse_mass) + ", inverse inertia " +
                      figure(bodies[b].inverse_inertia) + "; expected finite values >= 0");
  const int n = static_cast<int>(contacts.size());
  // Each moving particle's list of contact sides, in contact order.
  std::vector<std::vector<ContactSide<dim>>> sides(bodies.size());
  for (int c = 0; c < n; ++c) {
    const CdContact<dim>& contact = contacts[c];
    check_contact(contact, c, bodies.size());
    const auto add = [&](int body, const Vec<dim>& lever, double sign) {
      const BodyMobility& m = bodies[body];
      if (!m.moves()) return;
      ContactSide<dim> side;
      side.contact = c;
      side.translation = (sign * std::sqrt(m.inverse_mass)) * contact.frame;
      side.rotation = (sign * std::sqrt(m.inverse_inertia)) * contact.frame *
                      lever_operator<dim>(lever).transpose();
      sides[body].push_back(side);
    };
    const bool i_moves = bodies[contact.i].moves();
    const bool j_moves = contact.j != kObstacle && bodies[contact.j].moves();
    require_input(i_moves || j_moves,
                  "contact " + std::to_string(c) + " between particle " +
                      std::to_string(contact.i) + " and " +
                      (contact.j == kObstacle ? std::string("an obstacle")
                                              : "particle " + std::to_string(contact.j)) +
                      ": neither side moves (W_cc would be 0)");
    add(contact.i, contact.lever_i, -1);
    if (contact.j != kObstacle) add(contact.j, contact.lever_j, +1);
  }
  std::vector<Block> diagonal(n, Block::Zero());
  std::vector<std::size_t> row_start{0};
  std::vector<int> column;
  std::vector<Block> block;
  std::vector<std::pair<int, Block>> row;
  for (int c = 0; c < n; ++c) {
    row.clear();
    const CdContact<dim>& contact = contacts[c];
    for (int body : {contact.i, contact.j}) {
      if (body == kObstacle || !bodies[body].moves()) continue;
      const auto& list = sides[body];
      const auto self = std::find_if(list.begin(), list.end(),
                                     [c](const ContactSide<dim>& s) { return s.contact == c; });
      for (const ContactSide<dim>& other : list) {
        const Block part = self->translation * other.translation.transpose() +
                           self->rotation * other.rotation.transpose();
        if (other.contact == c)
          diagonal[c] += part;
        else
          row.emplace_back(other.contact, part);
      }
    }
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    // Two contacts that share both particles meet twice: one block, the sum.
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (!column.empty() && block.size() > row_start.back() && column.back() == row[k].first)
        block.back() += row[k].second;
      else {
        column.push_back(row[k].first);
        block.push_back(row[k].second);
      }
    }
    row_start.push_back(block.size());
  }
  return DelassusMatrix<dim>(std::move(diagonal), std::move(row_start), std::move(column),
                             std::move(block));
}

template <int dim>
std::vector<Vec<dim>> relative_velocities(const std::vector<CdContact<dim>>& contacts,
                                          const std::vector<Vec<dim>>& velocity,
                                          const std::vector<AngularVec<dim>>& angular_velocity) {
  std::vector<Vec<dim>> u(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const CdContact<dim>& k = contacts[c];
    Vec<dim> v = -(velocity[k.i] + cross<dim>(angular_velocity[k.i], k.lever_i));
    if (k.j != kObstacle) v += velocity[k.j] + cross<dim>(angular_velocity[k.j], k.lever_j);
    u[c] = k.frame * v;
  }
  return u;
}

template <int dim>
void add_contact_impulses(const std::vector<CdContact<dim>>& contacts,
                          const std::vector<Vec<dim>>& r, std::vector<Vec<dim>>& impulse,
                          std::vector<AngularVec<dim>>& angular_impulse) {
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const CdContact<dim>& k = contacts[c];
    const Vec<dim> p = k.frame.transpose() * r[c];  // on j; −p on i
    impulse[k.i] -= p;
    angular_impulse[k.i] -= moment<dim>(k.lever_i, p);
    if (k.j == kObstacle) continue;
    impulse[k.j] += p;
    angular_impulse[k.j] += moment<dim>(k.lever_j, p);
  }
}

#define FORCECHAIN_CD_DELASSUS(dim)                                                             \
  template BodyMobility ball_mobility<dim>(double, double);                                     \
  template Mat<dim> contact_frame<dim>(const Vec<dim>&);                                        \
  template CdContact<dim> particle_contact<dim>(int, int, const Vec<dim>&, const Vec<dim>&,     \
                                                const Vec<dim>&, const Vec<dim>&);              \
  template CdContact<dim> obstacle_contact<dim>(int, const Vec<dim>&, const Vec<dim>&,          \
                                                const Vec<dim>&);                               \
  template DelassusMatrix<dim> delassus_operator<dim>(const std::vector<CdContact<dim>>&,       \
                                                      const std::vector<BodyMobility>&);        \
  template std::vector<Vec<dim>> relative_velocities<dim>(const std::vector<CdContact<dim>>&,   \
                                                          const std::vector<Vec<dim>>&,         \
                                                          const std::vector<AngularVec<dim>>&); \
  template void add_contact_impulses<dim>(const std::vector<CdContact<dim>>&,                   \
                                          const std::vector<Vec<dim>>&, std::vector<Vec<dim>>&, \
                                          std::vector<AngularVec<dim>>&);
FORCECHAIN_CD_DELASSUS(2)
FORCECHAIN_CD_DELASSUS(3)
#undef FORCECHAIN_CD_DELASSUS

}  // namespace forcechain::dem
