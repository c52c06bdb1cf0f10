#include "core/sphere_deposition.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"

// Hand-written on purpose, as the 2D deposition (core/packing_generation.cpp): no listed
// library has a deposition generator; the motion is a few closed forms on circles.

namespace forcechain::deposition {

namespace {

const V3 gravity(0, -1, 0);

// The angle φ ∈ [0, φ_low] along a descending arc at which the height of the radial
// direction, e(φ)_y = e1_y cos φ + e2_y sin φ = M cos(φ + ψ), falls to `level`; φ_low, the
// arc's lowest point, when it stays above; 0 when it starts below.
double angle_at_height(const Arc& arc, double level) {
  const double e1y = arc.e1.y(), e2y = std::min(0.0, arc.e2.y());
  const double amplitude = std::hypot(e1y, e2y);
  if (amplitude == 0) return 0;
  const double psi = std::atan2(-e2y, e1y), lowest = M_PI - psi;
  const double c = level / amplitude;
  if (c <= -1) return lowest;
  if (c >= 1) return 0;
  return std::clamp(std::acos(c) - psi, 0.0, lowest);
}

std::string describe(const std::vector<V3>& normals) {
  std::ostringstream text;
  text.precision(17);
  for (const V3& n : normals) text << " (" << n.x() << ", " << n.y() << ", " << n.z() << ")";
  return text.str();
}

}  // namespace

Descent descent(const std::vector<V3>& n, double tolerance) {
  const int m = static_cast<int>(n.size());
  // Held: −g = Σ λ_i n_i with λ ≥ 0 on three supports (Carathéodory: three suffice in 3D).
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j)
      for (int k = j + 1; k < m; ++k) {
        const double det = n[i].dot(n[j].cross(n[k]));
        if (std::abs(det) < 1e-12) continue;
        // Cramer's rule for [n_i n_j n_k] λ = e_y.
        const V3 up = -gravity;
        const double li = up.dot(n[j].cross(n[k])) / det, lj = n[i].dot(up.cross(n[k])) / det,
                     lk = n[i].dot(n[j].cross(up)) / det;
        if (li >= -tolerance && lj >= -tolerance && lk >= -tolerance) return {};
      }

  // Otherwise the projection of g on the cone is d = g + Σ_A λ_i n_i over an active set A of
  // at most two supports (those ⊥ d), with λ ≥ 0 and d·n_j ≥ 0 off A (the KKT conditions of
  // min |d − g|² on the cone). Exactly one set qualifies; within the tolerance, take the
  // steepest of those that do.
  Descent best;
  double best_speed = -1;
  auto enters_none = [&](const V3& d, int a, int b) {
    const V3 unit = d.normalized();
    for (int j = 0; j < m; ++j)
      if (j != a && j != b && unit.dot(n[j]) < -tolerance) return false;
    return true;
  };
  auto consider = [&](Descent::Motion motion, int a, int b, const V3& d) {
    const double speed = d.norm();
    if (speed > best_speed) {
      best = {motion, a, b, d / speed};
      best_speed = speed;
    }
  };
  if (enters_none(gravity, -1, -1)) consider(Descent::Motion::fall, -1, -1, gravity);
  for (int i = 0; i < m; ++i) {
    const double force = n[i].y();  // λ_i = −g·n_i
    if (force <= tolerance) continue;
    const V3 d = gravity + force * n[i];
    if (d.norm() < 1e-12) return {};  // the floor, or exactly on top of a sphere
    if (enters_none(d, i, -1)) consider(Descent::Motion::roll_on_one, i, -1, d);
  }
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      V3 t = n[i].cross(n[j]);
      if (t.norm() < 1e-9) continue;
      t.normalize();
      const V3 d = gravity.dot(t) * t;
      // λ from the Gram system of n_i, n_j for d − g (which lies in their plane).
      const double c = n[i].dot(n[j]), ri = n[i].dot(d - gravity), rj = n[j].dot(d - gravity);
      const double li = (ri - c * rj) / (1 - c * c), lj = (rj - c * ri) / (1 - c * c);
      if (li < -tolerance || lj < -tolerance) continue;
      if (d.norm() < tolerance) return {};  // gravity in the plane of two pushing normals
      if (enters_none(d, i, j)) consider(Descent::Motion::roll_on_two, i, j, d);
    }
  if (best_speed < 0)
    throw NumericalError(
        "sequential deposition: no descent found for a sphere on supports of "
        "normals" +
        describe(n));
  return best;
}

V3 Arc::at(double phi) const { return centre + radius * (std::cos(phi) * e1 + std::sin(phi) * e2); }

Arc roll_on_one(const V3& x, const Constraint& s) {
  Arc arc;
  arc.centre = s.point;
  arc.radius = s.reach;
  arc.e1 = (x - s.point).normalized();
  V3 down = gravity + arc.e1.y() * arc.e1;                            // g minus its normal part
  if (down.norm() < 1e-12) down = V3::UnitX() - arc.e1.x() * arc.e1;  // on the very top
  arc.e2 = down.normalized();
  arc.end = angle_at_height(arc, 0);  // the force λ = n_y = e(φ)_y vanishes at the equator
  arc.leaves = 0;
  return arc;
}

Arc roll_on_two(const V3& x, const Constraint& a, const Constraint& b, const V3& direction) {
  V3 axis, centre;
  double radius;
  if (b.sphere) {
    const V3 ab = b.point - a.point;
    const double distance = ab.norm();
    axis = ab / distance;
    const double along =
        (a.reach * a.reach - b.reach * b.reach + distance * distance) / (2 * distance);
    centre = a.point + along * axis;
    radius = std::sqrt(std::max(0.0, a.reach * a.reach - along * along));
  } else {
    axis = b.normal;
    const double offset = (a.point - b.point).dot(axis) - b.reach;  // c_a from the centres' plane
    centre = a.point - offset * axis;
    radius = std::sqrt(std::max(0.0, a.reach * a.reach - offset * offset));
  }
  Arc arc;
  arc.centre = centre;
  arc.radius = radius;
  const V3 radial = (x - centre) - (x - centre).dot(axis) * axis;
  arc.e1 = radial.normalized();
  arc.e2 = axis.cross(arc.e1);
  if (arc.e2.dot(direction) < 0) arc.e2 = -arc.e2;

  // Normal forces along the arc. Both normals lie in the plane of the axis u and e(φ):
  // n = α e(φ) + β u, α = ρ/reach, β = (o − c)·u/reach for a sphere, α = 0, β = n·u for a
  // wall. Balancing the normal part of −g, u_y u + e(φ)_y e(φ), gives
  //   λ_a = (e_y β_b − α_b u_y)/det,  λ_b = (α_a u_y − β_a e_y)/det,  det = α_a β_b − α_b β_a,
  // linear in e(φ)_y, which decreases along the descent: each force vanishes at most once.
  const double alpha_a = radius / a.reach, beta_a = (centre - a.point).dot(axis) / a.reach;
  const double alpha_b = b.sphere ? radius / b.reach : 0.0,
               beta_b = b.sphere ? (centre - b.point).dot(axis) / b.reach : b.normal.dot(axis);
  const double det = alpha_a * beta_b - alpha_b * beta_a, uy = axis.y();
  arc.end = angle_at_height(arc, -2);  // the lowest point
  arc.leaves = -1;
  if (det != 0) {
    if (beta_b / det > 0) {
      const double phi = angle_at_height(arc, alpha_b * uy / beta_b);
      if (phi < arc.end) arc.end = phi, arc.leaves = 0;
    }
    if (-beta_a / det > 0) {
      const double phi = angle_at_height(arc, alpha_a * uy / beta_a);
      if (phi < arc.end) arc.end = phi, arc.leaves = 1;
    }
  }
  return arc;
}

double first_contact(const Arc& arc, const Constraint& c, bool touching, double at_start) {
  // gap(φ) = A cos φ + B sin φ + C: for a sphere the squared distance minus reach², for a
  // plane the signed distance minus reach (|x(φ) − o| = ρ makes both sinusoidal).
  const V3 w = arc.centre - c.point;
  double A, B, C;
  if (c.sphere) {
    A = 2 * arc.radius * w.dot(arc.e1);
    B = 2 * arc.radius * w.dot(arc.e2);
    C = w.squaredNorm() + arc.radius * arc.radius - c.reach * c.reach;
  } else {
    A = arc.radius * arc.e1.dot(c.normal);
    B = arc.radius * arc.e2.dot(c.normal);
    C = w.dot(c.normal) - c.reach;
  }
  constexpr double none = std::numeric_limits<double>::infinity();
  const double amplitude = std::hypot(A, B);
  if (amplitude == 0) return none;
  const double q = -C / amplitude;
  if (q <= -1 || q >= 1) return none;  // the circle never crosses the surface
  // Downward crossing: cos(φ − θ) = q with φ − θ ∈ (0, π).
  double phi = std::atan2(B, A) + std::acos(q);
  while (phi > M_PI) phi -= 2 * M_PI;
  while (phi <= -M_PI) phi += 2 * M_PI;
  if (phi < -at_start)
    phi += 2 * M_PI;
  else if (phi <= at_start)
    phi = touching ? phi + 2 * M_PI : 0.0;
  return phi <= arc.end ? phi : none;
}

// ---------------------------------------------------------------------------------------
// The heap
// ---------------------------------------------------------------------------------------

namespace {

enum class SupportKind { none, sphere, floor, wall_x0, wall_x1, wall_z0, wall_z1 };

struct Support {
  SupportKind kind = SupportKind::none;
  int sphere = -1;
  bool operator==(const Support& o) const { return kind == o.kind && sphere == o.sphere; }
};

bool contains(const std::vector<Support>& list, const Support& s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

// The placed spheres in a grid of cells at least d_max wide: columns in (x, z) tiling
// [0, W] × [0, D], rows in y added as the heap rises. Each query visits O(1) cells.
class SphereHeap {
 public:
  SphereHeap(double width, double depth, double d_max, std::size_t capacity)
      : width_(width), depth_(depth), r_max_(0.5 * d_max), h_y_(d_max) {
    nx_ = std::max<long>(1, static_cast<long>(std::floor(width / d_max)));
    nz_ = std::max<long>(1, static_cast<long>(std::floor(depth / d_max)));
    h_x_ = width / nx_;
    h_z_ = depth / nz_;
    column_top_.assign(nx_ * nz_, -1);
    center.reserve(capacity);
    radius.reserve(capacity);
  }

  std::vector<V3> center;
  std::vector<double> radius;

  void add(const V3& c, double r) {
    const int index = static_cast<int>(center.size());
    center.push_back(c);
    radius.push_back(r);
    const long row = row_of(c.y()), column = col_x(c.x()) + nx_ * col_z(c.z());
    if (row >= rows_) {
      cells_.resize(static_cast<std::size_t>((row + 1) * nx_ * nz_));
      rows_ = row + 1;
    }
    cells_[row * nx_ * nz_ + column].push_back(index);
    column_top_[column] = std::max(column_top_[column], row);
  }

  Constraint constraint(const Support& s, double r) const {
    switch (s.kind) {
      case SupportKind::sphere:
        return {true, center[s.sphere], V3::Zero(), r + radius[s.sphere]};
      case SupportKind::floor:
        return {false, V3::Zero(), V3::UnitY(), r};
      case SupportKind::wall_x0:
        return {false, V3::Zero(), V3::UnitX(), r};
      case SupportKind::wall_x1:
        return {false, V3(width_, 0, 0), -V3::UnitX(), r};
      case SupportKind::wall_z0:
        return {false, V3::Zero(), V3::UnitZ(), r};
      default:
        return {false, V3(0, 0, depth_), -V3::UnitZ(), r};
    }
  }

  struct Landing {
    double y;
    Support support;
  };

  // Free fall of a sphere of radius r along −y through (x, z) from height y_from: the highest
  // contact height ≤ y_from among the floor and the placed spheres not in `exclude`.
  Landing fall(double x, double z, double r, double y_from,
               const std::vector<Support>& exclude) const {
    Landing best{r, {SupportKind::floor, -1}};
    const double reach = r + r_max_;
    const long x0 = col_x(x - reach), x1 = col_x(x + reach), z0 = col_z(z - reach),
               z1 = col_z(z + reach);
    long top = -1;
    for (long cz = z0; cz <= z1; ++cz)
      for (long cx = x0; cx <= x1; ++cx) top = std::max(top, column_top_[cx + nx_ * cz]);
    long row = std::isfinite(y_from) ? std::min(top, row_of(y_from)) : top;
    for (; row >= 0; --row) {
      // Spheres of this row have y < (row + 1)·h, so contact heights below (row + 1)·h + reach.
      if ((row + 1) * h_y_ + reach <= best.y) break;
      for (long cz = z0; cz <= z1; ++cz)
        for (long cx = x0; cx <= x1; ++cx)
          for (int k : cells_[(row * nz_ + cz) * nx_ + cx]) {
            const double dx = x - center[k].x(), dz = z - center[k].z(), contact = r + radius[k];
            const double h2 = dx * dx + dz * dz;
            if (h2 >= contact * contact) continue;
            const double y = center[k].y() + std::sqrt(contact * contact - h2);
            if (y > y_from + 1e-12 * contact || y <= best.y) continue;
            if (contains(exclude, {SupportKind::sphere, k})) continue;
            best = {y, {SupportKind::sphere, k}};
          }
    }
    return best;
  }

  // Calls f(k) for the placed spheres that may touch a sphere of radius r whose centre lies
  // on the arc (the cells within r + r_max of the arc's circle).
  template <class F>
  void for_each_near(const Arc& arc, double r, F&& f) const {
    const V3 axis = arc.e1.cross(arc.e2);
    V3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      const double half = arc.radius * std::sqrt(std::max(0.0, 1 - axis[d] * axis[d])) + r + r_max_;
      lo[d] = arc.centre[d] - half;
      hi[d] = arc.centre[d] + half;
    }
    const long x0 = col_x(lo.x()), x1 = col_x(hi.x()), z0 = col_z(lo.z()), z1 = col_z(hi.z());
    const long y0 = row_of(lo.y()), y1 = std::min(rows_ - 1, row_of(hi.y()));
    for (long row = y0; row <= y1; ++row)
      for (long cz = z0; cz <= z1; ++cz)
        for (long cx = x0; cx <= x1; ++cx)
          for (int k : cells_[(row * nz_ + cz) * nx_ + cx]) f(k);
  }

  // The side walls a sphere of radius r at x touches.
  void add_touched_walls(const V3& x, double r, std::vector<Support>& contacts) const {
    const double tolerance = 1e-12 * std::max(width_, depth_);
    auto touch = [&](bool touching, SupportKind kind) {
      if (touching && !contains(contacts, {kind, -1})) contacts.push_back({kind, -1});
    };
    touch(x.x() - r <= tolerance, SupportKind::wall_x0);
    touch(width_ - r - x.x() <= tolerance, SupportKind::wall_x1);
    touch(x.z() - r <= tolerance, SupportKind::wall_z0);
    touch(depth_ - r - x.z() <= tolerance, SupportKind::wall_z1);
  }

 private:
  long col_x(double x) const {
    return std::clamp<long>(static_cast<long>(std::floor(x / h_x_)), 0, nx_ - 1);
  }
  long col_z(double z) const {
    return std::clamp<long>(static_cast<long>(std::floor(z / h_z_)), 0, nz_ - 1);
  }
  long row_of(double y) const {
    return std::max<long>(0, static_cast<long>(std::floor(std::min(y, 1e15 * h_y_) / h_y_)));
  }

  double width_, depth_, r_max_, h_x_ = 1, h_y_, h_z_ = 1;
  long nx_ = 1, nz_ = 1, rows_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<long> column_top_;
};

}  // namespace

SphereHeapResult deposit_spheres(const SizeDistribution& sizes, std::size_t particles, double width,
                                 double depth, RandomStream& random, Progress& progress) {
  SphereHeap heap(width, depth, sizes.d_max, particles);
  constexpr int max_moves = 10000;
  const std::vector<SupportKind> planes = {SupportKind::floor, SupportKind::wall_x0,
                                           SupportKind::wall_x1, SupportKind::wall_z0,
                                           SupportKind::wall_z1};
  double top = 0;

  for (std::size_t n = 0; n < particles; ++n) {
    const double r = 0.5 * sizes.sample_diameter(3, random);
    V3 x;
    x.x() = random.uniform(r, width - r);
    x.z() = random.uniform(r, depth - r);
    std::vector<Support> contacts;

    auto fall = [&](double y_from) {
      x.x() = std::clamp(x.x(), r, width - r);
      x.z() = std::clamp(x.z(), r, depth - r);
      const auto landing = heap.fall(x.x(), x.z(), r, y_from, contacts);
      x.y() = landing.y;
      contacts = {landing.support};
      heap.add_touched_walls(x, r, contacts);
    };
    // Moves the centre along the arc kept on `kept` (never a new contact with them, nor with
    // `leaving`) up to the first new contact. Returns false when the arc ends first.
    auto travel = [&](const Arc& arc, const std::vector<Support>& kept, const Support& leaving) {
      double first = std::numeric_limits<double>::infinity();
      Support hit;
      auto consider = [&](const Support& s) {
        if (contains(kept, s) || s == leaving) return;
        const double phi = first_contact(arc, heap.constraint(s, r), contains(contacts, s));
        if (phi < first) first = phi, hit = s;
      };
      for (SupportKind kind : planes) consider({kind, -1});
      heap.for_each_near(arc, r, [&](int k) { consider({SupportKind::sphere, k}); });
      if (first == std::numeric_limits<double>::infinity()) {
        x = arc.at(arc.end);
        contacts = kept;
        return false;
      }
      if (first > 0) {
        x = arc.at(first);
        contacts = kept;
      }
      contacts.push_back(hit);
      heap.add_touched_walls(x, r, contacts);
      return true;
    };

    fall(std::numeric_limits<double>::infinity());
    Support forced_on, leaving;  // after a support lets go: roll on the other, away from it
    int moves = 0;
    while (!contains(contacts, {SupportKind::floor, -1})) {  // the floor alone holds it
      if (++moves > max_moves) {
        std::ostringstream text;
        text << "sequential deposition: sphere " << n << " (radius " << r
             << ") found no stable position after " << max_moves << " moves, at (" << x.x() << ", "
             << x.y() << ", " << x.z() << ")";
        throw NumericalError(text.str());
      }
      if (forced_on.kind != SupportKind::none) {
        const Support on = forced_on, away = leaving;
        forced_on = leaving = Support{};
        if (on.kind != SupportKind::sphere) {
          fall(x.y());
          continue;
        }
        const Arc arc = roll_on_one(x, heap.constraint(on, r));
        if (!travel(arc, {on}, away)) fall(x.y());
        continue;
      }
      std::vector<V3> normals;
      for (const Support& s : contacts) normals.push_back(heap.constraint(s, r).normal_at(x));
      const Descent step = descent(normals);
      if (step.motion == Descent::Motion::held) break;
      if (step.motion == Descent::Motion::fall) {
        fall(x.y());
        continue;
      }
      if (step.motion == Descent::Motion::roll_on_one) {
        const Support on = contacts[step.a];
        if (!travel(roll_on_one(x, heap.constraint(on, r)), {on}, Support{})) fall(x.y());
        continue;
      }
      // Rolling on two: the sphere support first (two walls never both push: a fall).
      Support a = contacts[step.a], b = contacts[step.b];
      if (a.kind != SupportKind::sphere) std::swap(a, b);
      if (a.kind != SupportKind::sphere) {
        fall(x.y());
        continue;
      }
      const Arc arc = roll_on_two(x, heap.constraint(a, r), heap.constraint(b, r), step.direction);
      if (travel(arc, {a, b}, Support{})) continue;
      if (arc.leaves < 0) break;  // the lowest point of the circle, both supports pushing
      forced_on = arc.leaves == 0 ? b : a;
      leaving = arc.leaves == 0 ? a : b;
    }
    heap.add(x, r);
    top = std::max(top, x.y() + r);
    progress.update(n + 1);
  }
  return {std::move(heap.center), std::move(heap.radius), top};
}

}  // namespace forcechain::deposition
