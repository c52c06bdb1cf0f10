#include "mesh/solid_domain.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace forcechain::mesh {

namespace {

struct Interval {
  double t0, t1;
};

// Total length of a union of intervals (sorted in place) and the mean of its parameter.
double union_length(std::vector<Interval>& pieces, double& mean_t) {
  std::sort(pieces.begin(), pieces.end(), [](Interval a, Interval b) { return a.t0 < b.t0; });
  double length = 0, moment = 0;
  double lo = 0, hi = -1;
  auto close = [&] {
    if (hi > lo) {
      length += hi - lo;
      moment += 0.5 * (hi * hi - lo * lo);
    }
  };
  for (const Interval& p : pieces) {
    if (p.t0 > hi) {
      close();
      lo = p.t0;
      hi = p.t1;
    } else {
      hi = std::max(hi, p.t1);
    }
  }
  close();
  mean_t = length > 0 ? moment / length : 0.5;
  return length;
}

}  // namespace

SolidDomain::SolidDomain(const Packing<2>& packing, const Box<2>& box,
                         const std::vector<std::array<int, 2>>& bridge_pairs, double width_factor)
    : box_(box) {
  double reach = 0;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    const double r = packing.radius[i];
    if (!box.contains(packing.center[i], r)) continue;  // cannot reach into the box
    disks_.push_back({packing.center[i], r});
    reach = std::max(reach, 2 * r);
  }
  if (width_factor > 0)
    for (const auto& [i, j] : bridge_pairs) {
      const Vec<2>& ci = packing.center[std::size_t(i)];
      const Vec<2>& cj = packing.center[std::size_t(j)];
      const double length = (cj - ci).norm();
      if (length <= 0) continue;
      const Vec<2> axis = (cj - ci) / length;
      const double half_width =
          width_factor * std::min(packing.radius[std::size_t(i)], packing.radius[std::size_t(j)]);
      bridges_.push_back({ci, axis, Vec<2>(-axis[1], axis[0]), length, half_width});
      reach = std::max(reach, length);
    }
  // Grid cells of about the largest shape (each shape meets a few cells), at most 1024 a side.
  cell_ = std::max(reach, box.extent().maxCoeff() / 1024);
  for (int d = 0; d < 2; ++d)
    n_[std::size_t(d)] = std::max<long>(1, long(std::ceil(box.extent()[d] / cell_)));
  const std::size_t shapes = disks_.size() + bridges_.size();
  std::vector<std::vector<int>> in_cell(std::size_t(n_[0] * n_[1]));
  auto coord = [&](double v, int d) {
    return std::clamp<long>(long(std::floor((v - box.min[d]) / cell_)), 0, n_[std::size_t(d)] - 1);
  };
  for (std::size_t s = 0; s < shapes; ++s) {
    Vec<2> lo, hi;
    if (s < disks_.size()) {
      lo = disks_[s].center.array() - disks_[s].radius;
      hi = disks_[s].center.array() + disks_[s].radius;
    } else {
      const Bridge& b = bridges_[s - disks_.size()];
      const Vec<2> end = b.origin + b.length * b.axis, side = b.half_width * b.normal.cwiseAbs();
      lo = b.origin.cwiseMin(end) - side;
      hi = b.origin.cwiseMax(end) + side;
    }
    for (long iy = coord(lo[1], 1); iy <= coord(hi[1], 1); ++iy)
      for (long ix = coord(lo[0], 0); ix <= coord(hi[0], 0); ++ix)
        in_cell[std::size_t(iy * n_[0] + ix)].push_back(int(s));
  }
  start_.assign(in_cell.size() + 1, 0);
  for (std::size_t c = 0; c < in_cell.size(); ++c) start_[c + 1] = start_[c] + in_cell[c].size();
  for (const auto& list : in_cell) shapes_.insert(shapes_.end(), list.begin(), list.end());
  seen_.assign(shapes, -1);
}

template <class F>
void SolidDomain::for_each_shape_near(const Vec<2>& lo, const Vec<2>& hi, F&& f) const {
  auto coord = [&](double v, int d) {
    return std::clamp<long>(long(std::floor((v - box_.min[d]) / cell_)), 0, n_[std::size_t(d)] - 1);
  };
  ++query_;
  for (long iy = coord(lo[1], 1); iy <= coord(hi[1], 1); ++iy)
    for (long ix = coord(lo[0], 0); ix <= coord(hi[0], 0); ++ix) {
      const std::size_t c = std::size_t(iy * n_[0] + ix);
      for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
        const int s = shapes_[k];
        if (seen_[std::size_t(s)] == query_) continue;
        seen_[std::size_t(s)] = query_;
        f(s);
      }
    }
}

bool SolidDomain::in_shape(int shape, const Vec<2>& x) const {
  if (std::size_t(shape) < disks_.size()) {
    const Disk& d = disks_[std::size_t(shape)];
    return (x - d.center).squaredNorm() <= d.radius * d.radius;
  }
  const Bridge& b = bridges_[std::size_t(shape) - disks_.size()];
  const Vec<2> d = x - b.origin;
  const double s = d.dot(b.axis);
  return s >= 0 && s <= b.length && std::abs(d.dot(b.normal)) <= b.half_width;
}

bool SolidDomain::contains(const Vec<2>& x) const {
  bool inside = false;
  for_each_shape_near(x, x, [&](int s) { inside = inside || in_shape(s, x); });
  return inside;
}

bool SolidDomain::on_outline(int shape, const Vec<2>& x) const {
  if (!box_.contains(x)) return false;
  bool interior = false;
  for_each_shape_near(x, x, [&](int s) { interior = interior || (s != shape && in_shape(s, x)); });
  return !interior;
}

bool SolidDomain::nearest_outline_point(const Vec<2>& x, double reach, Vec<2>& point) const {
  std::vector<std::pair<double, Vec<2>>> feet;
  const Vec<2> r = Vec<2>::Constant(reach);
  for_each_shape_near(x - r, x + r, [&](int s) {
    if (std::size_t(s) < disks_.size()) {
      const Disk& d = disks_[std::size_t(s)];
      const Vec<2> u = x - d.center;
      const double norm = u.norm();
      if (norm <= 0 || std::abs(norm - d.radius) > reach) return;
      feet.emplace_back(std::abs(norm - d.radius), d.center + d.radius / norm * u);
    } else {
      const Bridge& b = bridges_[std::size_t(s) - disks_.size()];
      const Vec<2> u = x - b.origin;
      const double along = std::clamp(u.dot(b.axis), 0.0, b.length);
      for (double side : {-1.0, 1.0}) {
        const Vec<2> q = b.origin + along * b.axis + side * b.half_width * b.normal;
        const double distance = (x - q).norm();
        if (distance <= reach) feet.emplace_back(distance, q);
      }
    }
  });
  std::sort(feet.begin(), feet.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // A foot is on the outline unless another shape holds it (the foot is then inside the
  // solid): which shape a foot came from no longer matters, so test every shape but allow
  // the boundary (closed sets would hold their own feet).
  for (const auto& [distance, q] : feet) {
    if (!box_.contains(q)) continue;
    bool interior = false;
    for_each_shape_near(q, q, [&](int s) {
      if (interior || !in_shape(s, q)) return;
      // Inside s by more than rounding: q is interior to the solid.
      if (std::size_t(s) < disks_.size()) {
        const Disk& d = disks_[std::size_t(s)];
        interior = (q - d.center).norm() < d.radius * (1 - 1e-12);
      } else {
        const Bridge& b = bridges_[std::size_t(s) - disks_.size()];
        const Vec<2> u = q - b.origin;
        const double along = u.dot(b.axis), tol = 1e-12 * b.length;
        interior = along > tol && along < b.length - tol &&
                   std::abs(u.dot(b.normal)) < b.half_width * (1 - 1e-12);
      }
    });
    if (!interior) {
      point = q;
      return true;
    }
  }
  return false;
}

std::vector<Vec<2>> SolidDomain::outline_points(double spacing, double closest) const {
  std::vector<std::pair<int, Vec<2>>> candidates;  // (shape, point moved inward)
  const double inward = 1e-9 * spacing;
  for (std::size_t k = 0; k < disks_.size(); ++k) {
    const Disk& d = disks_[k];
    const long n = std::max<long>(3, long(std::ceil(2 * M_PI * d.radius / spacing)));
    for (long i = 0; i < n; ++i) {
      const double phi = 2 * M_PI * double(i) / double(n);
      const Vec<2> u(std::cos(phi), std::sin(phi));
      if (on_outline(int(k), d.center + d.radius * u))
        candidates.emplace_back(int(k), d.center + (d.radius - inward) * u);
    }
  }
  for (std::size_t k = 0; k < bridges_.size(); ++k) {
    const Bridge& b = bridges_[k];
    const int shape = int(disks_.size() + k);
    const long n = std::max<long>(1, long(std::ceil(b.length / spacing)));
    for (long i = 0; i <= n; ++i)
      for (double side : {-1.0, 1.0}) {
        const Vec<2> on =
            b.origin + b.length * double(i) / double(n) * b.axis + side * b.half_width * b.normal;
        if (on_outline(shape, on)) candidates.emplace_back(shape, on - side * inward * b.normal);
      }
  }
  // Keep them at least `closest` apart and from the faces (greedy, in order), on a grid of
  // cells of side `closest`.
  std::vector<Vec<2>> kept;
  const double c = closest;
  const long nx = std::max<long>(1, long(std::ceil(box_.extent()[0] / c)));
  const long ny = std::max<long>(1, long(std::ceil(box_.extent()[1] / c)));
  std::vector<std::vector<int>> grid(std::size_t(nx * ny));
  auto cx = [&](double v, int d, long n) {
    return std::clamp<long>(long(std::floor((v - box_.min[d]) / c)), 0, n - 1);
  };
  for (const auto& [shape, x] : candidates) {
    if ((x - box_.min).minCoeff() < c || (box_.max - x).minCoeff() < c) continue;
    const long ix = cx(x[0], 0, nx), iy = cx(x[1], 1, ny);
    bool near = false;
    for (long jy = std::max<long>(0, iy - 1); jy <= std::min(ny - 1, iy + 1) && !near; ++jy)
      for (long jx = std::max<long>(0, ix - 1); jx <= std::min(nx - 1, ix + 1) && !near; ++jx)
        for (int k : grid[std::size_t(jy * nx + jx)])
          if ((kept[std::size_t(k)] - x).squaredNorm() < c * c) near = true;
    if (near) continue;
    grid[std::size_t(iy * nx + ix)].push_back(int(kept.size()));
    kept.push_back(x);
  }
  return kept;
}

bool SolidDomain::segment_interval(int shape, const Vec<2>& a, const Vec<2>& b, double& t0,
                                   double& t1) const {
  const Vec<2> d = b - a;
  t0 = 0;
  t1 = 1;
  if (std::size_t(shape) < disks_.size()) {
    const Disk& disk = disks_[std::size_t(shape)];
    const Vec<2> f = a - disk.center;
    const double A = d.squaredNorm(), B = f.dot(d), C = f.squaredNorm() - disk.radius * disk.radius;
    const double disc = B * B - A * C;
    if (!(A > 0) || disc <= 0) return false;
    const double sq = std::sqrt(disc);
    t0 = std::max(0.0, (-B - sq) / A);
    t1 = std::min(1.0, (-B + sq) / A);
    return t1 > t0;
  }
  // Liang–Barsky on the bridge's slabs 0 ≤ s ≤ L and |m| ≤ half width.
  const Bridge& br = bridges_[std::size_t(shape) - disks_.size()];
  const Vec<2> f = a - br.origin;
  const double slab[2][3] = {{f.dot(br.axis), d.dot(br.axis), 0.0},
                             {f.dot(br.normal), d.dot(br.normal), 0.0}};
  const double lo[2] = {0.0, -br.half_width}, hi[2] = {br.length, br.half_width};
  for (int k = 0; k < 2; ++k) {
    const double p0 = slab[k][0], dp = slab[k][1];
    if (dp == 0) {
      if (p0 < lo[k] || p0 > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0) / dp, tb = (hi[k] - p0) / dp;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0;
}

double SolidDomain::segment_in_solid(const Vec<2>& a, const Vec<2>& b, Vec<2>& centroid) const {
  std::vector<Interval> pieces;
  bool whole = false;
  for_each_shape_near(a.cwiseMin(b), a.cwiseMax(b), [&](int s) {
    if (whole) return;
    double t0, t1;
    if (!segment_interval(s, a, b, t0, t1)) return;
    if (t0 <= 0 && t1 >= 1) whole = true;
    pieces.push_back({t0, t1});
  });
  const double length = (b - a).norm();
  if (whole) {
    centroid = 0.5 * (a + b);
    return length;
  }
  double mean_t = 0.5;
  const double fraction = union_length(pieces, mean_t);
  centroid = a + mean_t * (b - a);
  return fraction * length;
}

double SolidDomain::polygon_in_solid(const std::vector<Vec<2>>& polygon, int strips) const {
  if (polygon.size() < 3) return 0;
  Vec<2> lo = polygon[0], hi = polygon[0];
  for (const auto& x : polygon) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double full = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec<2>& p = polygon[k];
    const Vec<2>& q = polygon[(k + 1) % polygon.size()];
    full += 0.5 * (p[0] * q[1] - p[1] * q[0]);
  }
  full = std::abs(full);
  // Inside one convex shape (all its vertices are), or meeting none.
  bool inside_one = false, meets_any = false;
  for_each_shape_near(lo, hi, [&](int s) {
    meets_any = true;
    if (inside_one) return;
    bool all = true;
    for (const auto& x : polygon) all = all && in_shape(s, x);
    inside_one = all;
  });
  if (inside_one) return full;
  if (!meets_any) return 0;
  // Midpoint rule over vertical strips: each line's chord of the convex polygon, cut by the
  // solid.
  const double width = (hi[0] - lo[0]) / strips;
  double area = 0, covered = 0;
  for (int k = 0; k < strips; ++k) {
    const double x = lo[0] + (k + 0.5) * width;
    double y0 = hi[1], y1 = lo[1];
    for (std::size_t e = 0; e < polygon.size(); ++e) {
      const Vec<2>& p = polygon[e];
      const Vec<2>& q = polygon[(e + 1) % polygon.size()];
      if ((p[0] - x) * (q[0] - x) > 0 || p[0] == q[0]) continue;
      const double y = p[1] + (x - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    if (y1 <= y0) continue;
    Vec<2> centroid;
    covered += (y1 - y0) * width;
    area += segment_in_solid(Vec<2>(x, y0), Vec<2>(x, y1), centroid) * width;
  }
  // The strips' chords sum to the polygon's area only to the rule's error: scale to it.
  return covered > 0 ? area * full / covered : 0.0;
}

double SolidDomain::area(double row) const {
  const long ny = std::max<long>(1, long(std::ceil(box_.extent()[1] / row)));
  const double hy = box_.extent()[1] / double(ny);
  double area = 0;
  for (long j = 0; j < ny; ++j) {
    // Each row as a segment across the box: exact along x.
    const double y = box_.min[1] + (double(j) + 0.5) * hy;
    Vec<2> centroid;
    area += segment_in_solid(Vec<2>(box_.min[0], y), Vec<2>(box_.max[0], y), centroid) * hy;
  }
  return area;
}

}  // namespace forcechain::mesh
