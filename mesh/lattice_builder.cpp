#include "mesh/lattice_builder.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/hilbert_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "mesh/lattice_builder_detail.h"
#include "mesh/random_sequential_addition.h"

namespace forcechain::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
// Vertex info: index of the real point, −1 for a mirror image. Face info: its circumcentre
// (the Voronoi vertex), computed once and shared by the cells and the facets.
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<Point, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

using detail::seconds_since;

// ---------------------------------------------------------------------------------------
// Points.

// The circular boundary of a plate's hole or of a disk (LatticeShape), centred in the box.
struct Circle {
  bool active = false;
  bool hole = false;  // the domain is outside (plate) or inside (disk)
  Vec<2> center = Vec<2>::Zero();
  double radius = 0;
  bool in_domain(const Vec<2>& x, double tolerance) const {
    if (!active) return true;
    const double r = (x - center).norm();
    return hole ? r >= radius - tolerance : r <= radius + tolerance;
  }
};

Circle circle_of(const Box<2>& box, const LatticeParameters& p) {
  Circle c;
  c.active = p.shape != LatticeShape::box;
  c.hole = p.shape == LatticeShape::plate_with_hole;
  c.center = 0.5 * (box.min + box.max);
  c.radius = p.radius;
  return c;
}

// An even number of points on the circle, one at the top and one at the bottom, spaced ≤ the
// given arc length.
std::vector<Vec<2>> circle_points(const Circle& circle, double spacing) {
  const long m =
      std::max<long>(8, 2 * static_cast<long>(std::ceil(M_PI * circle.radius / spacing - 1e-9)));
  std::vector<Vec<2>> points;
  for (long k = 0; k < m; ++k) {
    const double theta = M_PI / 2 + 2 * M_PI * double(k) / double(m);
    points.push_back(circle.center + circle.radius * Vec<2>(k == m / 2 ? 0.0 : std::cos(theta),
                                                            k == 0       ? 1.0
                                                            : k == m / 2 ? -1.0
                                                                         : std::sin(theta)));
  }
  return points;
}

std::vector<Vec<2>> random_points(const Box<2>& box, const LatticeParameters& p,
                                  RandomStream& random, const Circle& circle) {
  const Vec<2> lo = box.min, hi = box.max;
  // Edge points, corners included, at L/⌈L/s⌉ ≤ s: the faces are covered by the cells of
  // these points only (an interior point is ≥ s from them, hence ≥ s·√3/2 from the faces).
  const long nx = detail::edge_segments(box.extent()[0], p.spacing);
  const long ny = detail::edge_segments(box.extent()[1], p.spacing);
  // The circle's points at about the mean bond length of saturated RSA, not at s: a rim denser
  // than the interior is a stiff skin (at s the hoop stress of the rim nodes of a stretched
  // plate with a hole ran 14–19 % above the continuum's, at 1.45 s 3–4 %, with the lattice's
  // ±7 % scatter).
  const std::vector<Vec<2>> on_circle =
      circle.active ? circle_points(circle, random_mean_bond_over_spacing * p.spacing)
                    : std::vector<Vec<2>>{};
  double chord = on_circle.size() > 1 ? (on_circle[1] - on_circle[0]).norm() : p.spacing;
  // The outline's points at the circle's spacing, none closer than 0.7 spacing to another.
  const double outline_closest = 0.7 * p.spacing;
  const std::vector<Vec<2>> on_outline =
      p.solid ? p.solid->outline_points(random_mean_bond_over_spacing * p.spacing, outline_closest)
              : std::vector<Vec<2>>{};
  if (p.solid) chord = std::min(chord, outline_closest);
  RandomSequentialAddition<2> rsa(box, p.spacing, {nx, ny}, chord);
  for (const auto& x : on_circle) rsa.force_insert(x);
  for (const auto& x : on_outline) rsa.force_insert(x);
  const bool faces = !circle.active || circle.hole;  // a disk has no points on the box faces
  for (long i = 0; faces && i <= nx; ++i) {
    const double x = detail::edge_coordinate(lo[0], box.extent()[0], hi[0], i, nx);
    rsa.force_insert(Vec<2>(x, lo[1]));
    rsa.force_insert(Vec<2>(x, hi[1]));
  }
  for (long j = 1; faces && j < ny; ++j) {
    const double y = detail::edge_coordinate(lo[1], box.extent()[1], hi[1], j, ny);
    rsa.force_insert(Vec<2>(lo[0], y));
    rsa.force_insert(Vec<2>(hi[0], y));
  }
  rsa.fill(p.max_consecutive_failures, random);
  if (p.solid) {
    // The pores' points near the outline would bound the solid's cells short of it: the
    // images do (triangulate).
    std::vector<Vec<2>> points;
    Vec<2> foot;
    for (const auto& x : rsa.points())
      if (p.solid->contains(x) || !p.solid->nearest_outline_point(x, 2 * p.spacing, foot))
        points.push_back(x);
    return points;
  }
  if (!circle.active) return rsa.points();
  // The box is saturated around the circle's points; keep the domain's side.
  std::vector<Vec<2>> points;
  for (const auto& x : rsa.points())
    if (circle.in_domain(x, 1e-9 * p.spacing)) points.push_back(x);
  return points;
}

std::vector<Vec<2>> triangular_points(const Box<2>& box, double h) {
  std::vector<Vec<2>> points;
  const double dy = h * std::sqrt(3.0) / 2;
  const double snap = 1e-9 * h;  // a row or column that reaches a face within rounding lies on it
  for (long j = 0;; ++j) {
    double y = box.min[1] + double(j) * dy;
    if (y > box.max[1] + snap) break;
    if (std::abs(y - box.max[1]) <= snap) y = box.max[1];
    const double x0 = box.min[0] + (j % 2 == 1 ? h / 2 : 0.0);
    for (long i = 0;; ++i) {
      double x = x0 + double(i) * h;
      if (x > box.max[0] + snap) break;
      if (std::abs(x - box.max[0]) <= snap) x = box.max[0];
      points.emplace_back(x, y);
    }
  }
  return points;
}

// ---------------------------------------------------------------------------------------
// Voronoi measures.

// Sutherland–Hodgman clipping of a convex polygon by the box, one face at a time. Points on
// a face get that face's coordinate exactly.
std::vector<Vec<2>> clip_to_box(std::vector<Vec<2>> polygon, const Box<2>& box) {
  std::vector<Vec<2>> out;
  for (int d = 0; d < 2; ++d)
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? box.min[d] : box.max[d];
      auto inside = [&](const Vec<2>& x) { return side == 0 ? x[d] >= bound : x[d] <= bound; };
      out.clear();
      const std::size_t n = polygon.size();
      for (std::size_t k = 0; k < n; ++k) {
        const Vec<2>& a = polygon[k];
        const Vec<2>& b = polygon[(k + 1) % n];
        const bool ia = inside(a), ib = inside(b);
        if (ia) out.push_back(a);
        if (ia != ib) {
          const double t = (bound - a[d]) / (b[d] - a[d]);
          Vec<2> x = a + t * (b - a);
          x[d] = bound;
          out.push_back(x);
        }
      }
      polygon.swap(out);
      if (polygon.empty()) return polygon;
    }
  return polygon;
}

double polygon_area(const std::vector<Vec<2>>& polygon) {
  double twice = 0;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec<2>& a = polygon[k];
    const Vec<2>& b = polygon[(k + 1) % n];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * twice;
}

// Liang–Barsky: the part of segment ab inside the box; false if none.
bool clip_segment(Vec<2>& a, Vec<2>& b, const Box<2>& box) {
  double t0 = 0, t1 = 1;
  const Vec<2> delta = b - a;
  for (int d = 0; d < 2; ++d) {
    const double p[2] = {-delta[d], delta[d]};
    const double q[2] = {a[d] - box.min[d], box.max[d] - a[d]};
    for (int k = 0; k < 2; ++k) {
      if (p[k] == 0) {
        if (q[k] < 0) return false;
      } else {
        const double t = q[k] / p[k];
        if (p[k] < 0)
          t0 = std::max(t0, t);
        else
          t1 = std::min(t1, t);
      }
    }
  }
  if (t0 > t1) return false;
  const Vec<2> a0 = a;
  if (t0 > 0) a = a0 + t0 * delta;
  if (t1 < 1) b = a0 + t1 * delta;
  return true;
}

// The parameters t ∈ (0, 1) where the segment a + t (b − a) crosses the circle, ascending.
std::vector<double> circle_crossings(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c, double R) {
  const Vec<2> d = b - a, f = a - c;
  const double A = d.squaredNorm(), B = 2 * f.dot(d), C = f.squaredNorm() - R * R;
  std::vector<double> t;
  const double disc = B * B - 4 * A * C;
  if (A <= 0 || disc <= 0) return t;
  const double root = std::sqrt(disc);
  for (double x : {(-B - root) / (2 * A), (-B + root) / (2 * A)})
    if (x > 0 && x < 1) t.push_back(x);
  return t;
}

// Area of a counter-clockwise polygon ∩ the disk (c, R): the sum over its edges of the signed
// area of triangle (c, a, b) ∩ disk, each edge split where it crosses the circle into pieces
// inside (triangle) or outside (circular sector).
double polygon_disk_area(const std::vector<Vec<2>>& polygon, const Vec<2>& c, double R) {
  double area = 0;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec<2> a = polygon[k] - c, b = polygon[(k + 1) % n] - c;
    std::vector<double> t{0.0};
    for (double x : circle_crossings(a, b, Vec<2>::Zero(), R)) t.push_back(x);
    t.push_back(1.0);
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const Vec<2> p = a + t[i] * (b - a), q = a + t[i + 1] * (b - a);
      const double cross = p[0] * q[1] - p[1] * q[0];
      if ((0.5 * (p + q)).squaredNorm() <= R * R)
        area += 0.5 * cross;
      else
        area += 0.5 * R * R * std::atan2(cross, p.dot(q));
    }
  }
  return area;
}

// The part of segment pq in the domain (outside the hole or inside the disk): its length and
// centroid.
double clip_segment_to_circle(const Vec<2>& p, const Vec<2>& q, const Circle& circle,
                              Vec<2>& centroid) {
  std::vector<double> t{0.0};
  for (double x : circle_crossings(p, q, circle.center, circle.radius)) t.push_back(x);
  t.push_back(1.0);
  double length = 0;
  Vec<2> moment = Vec<2>::Zero();
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const Vec<2> a = p + t[i] * (q - p), b = p + t[i + 1] * (q - p);
    if (!circle.in_domain(0.5 * (a + b), 0.0)) continue;
    const double l = (b - a).norm();
    length += l;
    moment += l * 0.5 * (a + b);
  }
  centroid = length > 0 ? Vec<2>(moment / length) : Vec<2>(0.5 * (p + q));
  return length;
}

bool inside_box(const std::vector<Vec<2>>& polygon, const Box<2>& box) {
  for (const auto& x : polygon)
    if (!box.contains(x)) return false;
  return true;
}

struct BondRecord {
  int a, b;
  double length, facet;
  Vec<2> facet_center;
};

// Triangulates the real points and their mirror images within `band` of the faces, and fills
// the Voronoi measures. Returns false if the band was too narrow (an unbounded real cell, or
// cells that do not tile the box), so that the caller widens it.
// Vertex info of the images: across a box face, across the circle, across a solid's outline.
constexpr int box_image = -1, circle_image = -2, outline_image = -3;

// The mirror image of a solid's point across the outline (2q − x, q its nearest point on it)
// if x is within `band` of the outline, the image lies in a pore, and no other part of the
// outline is nearer to it (at a pore's corners and in its narrow throats an image would cut
// another part's cells inside the solid).
bool outline_image_of(const SolidDomain& solid, const Vec<2>& x, double band, double on_face,
                      Vec<2>& image) {
  Vec<2> q;
  if (!solid.contains(x) || !solid.nearest_outline_point(x, band, q)) return false;
  const double distance = (x - q).norm();
  if (distance <= on_face) return false;  // on the outline: its own image
  image = 2 * q - x;
  Vec<2> other;
  return !solid.contains(image) && !solid.nearest_outline_point(image, 0.9 * distance, other);
}

bool triangulate(const std::vector<Vec<2>>& points, const Box<2>& box, double spacing, double band,
                 const Circle& circle, const SolidDomain* solid, double solid_area,
                 const std::vector<std::optional<Vec<2>>>& outline_image_of_point,
                 LatticeGeometry<2>& lattice, std::vector<char>& touches_circle) {
  std::vector<std::pair<Point, int>> sites;
  sites.reserve(points.size() + points.size() / 8);
  const double on_face = 1e-9 * spacing;  // a point on a face is its own mirror image
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec<2>& x = points[n];
    sites.emplace_back(Point(x[0], x[1]), int(n));
    if (!outline_image_of_point.empty() && outline_image_of_point[n]) {
      const Vec<2>& image = *outline_image_of_point[n];
      sites.emplace_back(Point(image[0], image[1]), outline_image);
    }
    if (circle.active) {  // the radial image r → 2R − r of the points within band of the circle
      const Vec<2> d = x - circle.center;
      const double r = d.norm(), R = circle.radius;
      const bool near = circle.hole ? r > R + on_face && r < R + band && r < 2 * R
                                    : r < R - on_face && r > R - band && r > on_face;
      if (near) {
        const Vec<2> image = circle.center + (2 * R - r) / r * d;
        sites.emplace_back(Point(image[0], image[1]), circle_image);
      }
      if (!circle.hole) continue;  // a disk needs no images across the box faces
    }
    // Reflections across no face, the low face or the high face, per axis; both → corner.
    std::array<std::array<double, 2>, 2> image;  // image[d][side]
    std::array<std::array<bool, 2>, 2> use{};
    for (int d = 0; d < 2; ++d) {
      const double dlo = x[d] - box.min[d], dhi = box.max[d] - x[d];
      use[d][0] = dlo > on_face && dlo < band;
      use[d][1] = dhi > on_face && dhi < band;
      image[d][0] = 2 * box.min[d] - x[d];
      image[d][1] = 2 * box.max[d] - x[d];
    }
    for (int sx = -1; sx < 2; ++sx)
      for (int sy = -1; sy < 2; ++sy) {
        if (sx < 0 && sy < 0) continue;
        if ((sx >= 0 && !use[0][std::size_t(sx)]) || (sy >= 0 && !use[1][std::size_t(sy)]))
          continue;
        sites.emplace_back(Point(sx < 0 ? x[0] : image[0][std::size_t(sx)],
                                 sy < 0 ? x[1] : image[1][std::size_t(sy)]),
                           box_image);
      }
  }
  Delaunay dt;
  dt.insert(sites.begin(), sites.end());  // spatially sorted insertion
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    f->info() = dt.circumcenter(f);

  const std::size_t n_nodes = points.size();
  lattice.node_cell.assign(n_nodes, {});
  lattice.node_volume.assign(n_nodes, 0.0);
  std::vector<Delaunay::Vertex_handle> vertex(n_nodes);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() >= 0) vertex[std::size_t(v->info())] = v;

  // One pass in node (Hilbert) order: the cell of node a from the circumcentres of its faces
  // (counter-clockwise), and its bonds to higher-numbered real neighbours b, whose facet is
  // the dual Voronoi edge. Bonds come out sorted by (a, b) without a global sort.
  // Written straight into the lattice's per-bond arrays: an intermediate array of records
  // was 150 MB of fresh memory at 1M nodes, and fresh memory costs 1.6 s/GB to touch on the
  // project's VM.
  const double t = lattice.thickness;
  lattice.bond_nodes.clear();
  lattice.bond_length.clear();
  lattice.bond_area.clear();
  lattice.bond_facet_center.clear();
  lattice.bond_facet_inertia.clear();
  for (auto* v : {&lattice.bond_length, &lattice.bond_area, &lattice.bond_facet_inertia})
    v->reserve(3 * n_nodes);
  lattice.bond_nodes.reserve(3 * n_nodes);
  lattice.bond_facet_center.reserve(3 * n_nodes);
  std::vector<BondRecord> around;
  touches_circle.assign(n_nodes, 0);
  double total = 0;
  for (std::size_t a = 0; a < n_nodes; ++a) {
    const auto v = vertex[a];
    std::vector<Vec<2>> cell;
    around.clear();
    auto f = dt.incident_faces(v), done = f;
    do {
      if (dt.is_infinite(f)) return false;
      cell.emplace_back(f->info().x(), f->info().y());
      const int i = f->index(v);
      const int b = f->vertex(Delaunay::ccw(i))->info();
      if (b == circle_image) touches_circle[a] = 1;
      if (b > int(a)) {
        const auto g = f->neighbor(Delaunay::cw(i));  // across the edge (a, b)
        if (dt.is_infinite(g)) return false;
        Vec<2> p(f->info().x(), f->info().y()), q(g->info().x(), g->info().y());
        if (clip_segment(p, q, box)) {
          Vec<2> center = 0.5 * (p + q);
          const double facet = circle.active ? clip_segment_to_circle(p, q, circle, center)
                               : solid       ? solid->segment_in_solid(p, q, center)
                                             : (q - p).norm();
          // A zero facet is a degenerate Delaunay edge (four cocircular points), not a pair
          // of Voronoi neighbours: it transmits nothing.
          if (facet > 1e-12 * spacing)
            around.push_back(
                {int(a), b, (points[std::size_t(b)] - points[a]).norm(), facet, center});
        }
      }
    } while (++f != done);
    if (!inside_box(cell, box)) cell = clip_to_box(std::move(cell), box);
    lattice.node_volume[a] = solid ? solid->polygon_in_solid(cell) : polygon_area(cell);
    if (circle.active) {  // the cell cut by the circle (exact circular segments)
      const double in_disk = polygon_disk_area(cell, circle.center, circle.radius);
      lattice.node_volume[a] = circle.hole ? lattice.node_volume[a] - in_disk : in_disk;
    }
    total += lattice.node_volume[a];
    lattice.node_cell[a] = std::move(cell);
    std::sort(around.begin(), around.end(),
              [](const BondRecord& x, const BondRecord& y) { return x.b < y.b; });
    for (const BondRecord& r : around) {
      lattice.bond_nodes.push_back({r.a, r.b});
      lattice.bond_length.push_back(r.length);
      lattice.bond_area.push_back(r.facet * t);
      lattice.bond_facet_center.push_back(r.facet_center);
      lattice.bond_facet_inertia.push_back(t * r.facet * r.facet * r.facet / 12);
    }
  }
  const double R = circle.radius;
  const double domain = solid            ? solid_area
                        : !circle.active ? box.volume()
                        : circle.hole    ? box.volume() - M_PI * R * R
                                         : M_PI * R * R;
  lattice.domain_volume = circle.active ? domain : 0.0;
  lattice.domain_volume_error = domain > 0 ? total / domain - 1 : 0.0;
  // The images bound the cells at a circle only approximately: a deficit of order
  // spacing³/R per boundary cell remains (measured ~1e-4 at R/spacing = 20), a larger one
  // means cells the band left unbounded. At a solid's outline the images are left out at the
  // pores' corners and throats, where the solid's cells then stop short of it.
  if (std::abs(lattice.domain_volume_error) > (circle.active || solid ? 1e-2 : 1e-9)) return false;

  const std::size_t n_bonds = lattice.bond_nodes.size();
  lattice.bond_kind.assign(n_bonds, BondKind::matrix);
  lattice.bond_is_contact.assign(n_bonds, false);
  return true;
}

void fill_boundary_sets(LatticeGeometry<2>& lattice, double spacing, const Circle& circle,
                        double load_arc, const std::vector<char>& touches_circle) {
  auto& sets = lattice.boundary_nodes;
  sets.clear();
  if (circle.active && !circle.hole) {  // a disk: its rim and the load arcs
    auto& rim = sets["rim"];
    for (std::size_t n = 0; n < lattice.nodes(); ++n)
      if (touches_circle[n]) rim.push_back(int(n));
    const double half_width = circle.radius * std::sin(load_arc) + 1e-12 * spacing;
    for (int n : rim) {
      const Vec<2> d = lattice.node_position[std::size_t(n)] - circle.center;
      if (std::abs(d[0]) <= half_width) sets[d[1] > 0 ? "top" : "bottom"].push_back(n);
    }
    sets["top"], sets["bottom"];
    if (!rim.empty())  // the lowest rim node
      sets["corner"].push_back(*std::min_element(rim.begin(), rim.end(), [&](int a, int b) {
        return lattice.node_position[std::size_t(a)][1] < lattice.node_position[std::size_t(b)][1];
      }));
    return;
  }
  detail::fill_box_sets(lattice, spacing);
  if (circle.active) {
    auto& hole = sets["hole"];
    for (std::size_t n = 0; n < lattice.nodes(); ++n)
      if (touches_circle[n]) hole.push_back(int(n));
  }
}

}  // namespace

template <>
LatticeGeometry<2> build_lattice<2>(const Box<2>& box, const LatticeParameters& p,
                                    RandomStream& random, const Reporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  const Vec<2> extent = box.extent();
  detail::check_parameters(box, p);
  require_input(p.type != LatticeType::fcc,
                "lattice: \"Type\" = fcc is a 3D lattice; in 2D the regular lattice is triangular");
  require_input(!p.solid || (p.type == LatticeType::random && p.shape == LatticeShape::box),
                "lattice: a lattice conforming to the pores is a random lattice of the box");
  const Circle circle = circle_of(box, p);
  if (circle.active) {
    const double half = 0.5 * extent.minCoeff();
    std::ostringstream s;
    s << "lattice: \"Radius\" = " << p.radius << " m must be at least two spacings ("
      << 2 * p.spacing << " m) and "
      << (circle.hole ? "leave two spacings to the box faces (at most "
                      : "fit in the box (at most ")
      << (circle.hole ? half - 2 * p.spacing : half) << " m)";
    require_input(std::isfinite(p.radius) && p.radius >= 2 * p.spacing &&
                      p.radius <= (circle.hole ? half - 2 * p.spacing : half * (1 + 1e-12)),
                  s.str());
  }
  std::vector<Vec<2>> points = p.type == LatticeType::random ? random_points(box, p, random, circle)
                                                             : triangular_points(box, p.spacing);
  if (circle.active && p.type == LatticeType::triangular) {
    std::vector<Vec<2>> kept;
    for (const auto& x : points)
      if (circle.in_domain(x, 1e-9 * p.spacing)) kept.push_back(x);
    points.swap(kept);
  }
  const double t_points = seconds_since(start);

  // Hilbert order: neighbours in space are neighbours in memory (assembly, solver bandwidth).
  {
    std::vector<Point> sorted;
    sorted.reserve(points.size());
    for (const auto& x : points) sorted.emplace_back(x[0], x[1]);
    CGAL::hilbert_sort(sorted.begin(), sorted.end());
    for (std::size_t n = 0; n < points.size(); ++n)
      points[n] = Vec<2>(sorted[n].x(), sorted[n].y());
  }

  LatticeGeometry<2> lattice;
  lattice.box = box;
  lattice.thickness = p.thickness;
  if (circle.active) (circle.hole ? lattice.hole_radius : lattice.disk_radius) = p.radius;
  if (circle.active && !circle.hole) lattice.load_arc = p.load_arc;
  // Mirror band: the cells of a saturated lattice reach about one spacing from their node, so
  // a few spacings are exact; an unsaturated one (few trials) can have larger holes, so widen
  // until the cells tile the box. A band wider than the box mirrors every point, which is exact.
  const double band_max = std::max(extent[0], extent[1]) + 2 * p.spacing;
  double band = std::min(4 * p.spacing, band_max);
  std::vector<char> touches_circle;
  // The solid's area and the outline's images do not depend on the band: once.
  const double solid_area = p.solid ? p.solid->area(p.spacing / 8) : 0.0;
  std::vector<std::optional<Vec<2>>> outline_images;
  if (p.solid)
    for (const auto& x : points) {
      Vec<2> image;
      outline_images.push_back(outline_image_of(*p.solid, x, 2 * p.spacing, 1e-9 * p.spacing, image)
                                   ? std::optional<Vec<2>>(image)
                                   : std::nullopt);
    }
  while (!triangulate(points, box, p.spacing, band, circle, p.solid, solid_area, outline_images,
                      lattice, touches_circle)) {
    if (band >= band_max && p.solid) {
      // The pores' points are dropped, and the images placed, within two spacings of the
      // outline: an unsaturated lattice's cells reach farther.
      std::ostringstream s;
      s << "lattice: \"Pore boundaries\" = conforming needs a saturated random lattice; the "
           "cells of this one (\"Maximum consecutive failures\" = "
        << p.max_consecutive_failures << ") miss its solid's area by "
        << lattice.domain_volume_error
        << " (relative) even with every point mirrored across the box: raise Maximum "
           "consecutive failures or set Pore boundaries = cut";
      throw InputError(s.str());
    }
    if (band >= band_max)
      throw NumericalError(
          "lattice: the Voronoi cells do not tile the box even with every point mirrored");
    band = std::min(2 * band, band_max);
  }
  detail::set_matrix_nodes(lattice, std::move(points));
  fill_boundary_sets(lattice, p.spacing, circle, p.load_arc, touches_circle);

  detail::report_lattice(reporter, p, lattice, t_points, seconds_since(start));
  return lattice;
}

namespace detail {

template <int dim>
void check_parameters(const Box<dim>& box, const LatticeParameters& p) {
  {
    std::ostringstream s;
    s << "lattice: \"Spacing\" = " << p.spacing << " must be positive and finite";
    require_input(std::isfinite(p.spacing) && p.spacing > 0, s.str());
  }
  const Vec<dim> extent = box.extent();
  require_input(extent.allFinite() && (extent.array() > 0).all(),
                "lattice: the box must have a positive extent along every axis");
  require_input(std::none_of(box.periodic.begin(), box.periodic.end(), [](bool b) { return b; }),
                "lattice: periodic boxes are not available yet for lattices");
  require_input(p.thickness > 0, "lattice: \"Thickness\" must be positive");
  require_input(p.type != LatticeType::random || p.max_consecutive_failures > 0,
                "lattice: \"Max consecutive failures\" must be at least 1");
}

template <int dim>
void fill_box_sets(LatticeGeometry<dim>& lattice, double spacing) {
  const Box<dim>& box = lattice.box;
  const double tol = 1e-12 * spacing;
  auto& sets = lattice.boundary_nodes;
  // Per axis, the low and the high face; the last axis is vertical (y in 2D, z in 3D, as the
  // lem stage's loading and MD's gravity and axial direction take it).
  const char* names2[2][2] = {{"left", "right"}, {"bottom", "top"}};
  const char* names3[3][2] = {{"left", "right"}, {"front", "back"}, {"bottom", "top"}};
  const auto& names = dim == 2 ? names2 : names3;
  for (int d = 0; d < dim; ++d)
    for (const char* name : names[d]) sets[name];  // present even if empty
  for (std::size_t n = 0; n < lattice.nodes(); ++n) {
    const Vec<dim>& x = lattice.node_position[n];
    for (int d = 0; d < dim; ++d) {
      if (std::abs(x[d] - box.min[d]) <= tol) sets[names[d][0]].push_back(int(n));
      if (std::abs(x[d] - box.max[d]) <= tol) sets[names[d][1]].push_back(int(n));
    }
  }
  const auto& bottom = sets["bottom"];
  if (!bottom.empty()) {
    sets["corner"].push_back(corner_node(lattice, bottom));
    sets["corner-right"].push_back(corner_node(lattice, bottom, true));
  }
}

template <int dim>
void set_matrix_nodes(LatticeGeometry<dim>& lattice, std::vector<Vec<dim>> points) {
  lattice.node_position = std::move(points);
  const std::size_t n = lattice.nodes();
  lattice.node_phase.assign(n, NodePhase::matrix);
  lattice.node_particle.assign(n, -1);
  lattice.node_bridge.assign(n, -1);
}

template <int dim>
void report_lattice(const Reporter& reporter, const LatticeParameters& p,
                    const LatticeGeometry<dim>& lattice, double seconds_points,
                    double seconds_total, const std::string& extra) {
  if (!reporter.active()) return;
  std::ostringstream s;
  s << (p.type == LatticeType::random       ? "random"
        : p.type == LatticeType::triangular ? "triangular"
                                            : "fcc")
    << " lattice: " << lattice.nodes() << " nodes, " << lattice.bonds()
    << " bonds, mean bond length " << mean_bond_length(lattice) << " m (spacing " << p.spacing
    << " m), smallest facet " << smallest_relative_facet(lattice)
    << (dim == 2 ? " of the mean bond length" : " of the mean bond length squared") << extra
    << ", points " << seconds_points << " s, total " << seconds_total << " s";
  reporter.message("lattice", s.str());
}

template void check_parameters<2>(const Box<2>&, const LatticeParameters&);
template void check_parameters<3>(const Box<3>&, const LatticeParameters&);
template void fill_box_sets<2>(LatticeGeometry<2>&, double);
template void fill_box_sets<3>(LatticeGeometry<3>&, double);
template void set_matrix_nodes<2>(LatticeGeometry<2>&, std::vector<Vec<2>>);
template void set_matrix_nodes<3>(LatticeGeometry<3>&, std::vector<Vec<3>>);
template void report_lattice<2>(const Reporter&, const LatticeParameters&,
                                const LatticeGeometry<2>&, double, double, const std::string&);
template void report_lattice<3>(const Reporter&, const LatticeParameters&,
                                const LatticeGeometry<3>&, double, double, const std::string&);

}  // namespace detail

template <int dim>
int corner_node(const LatticeGeometry<dim>& lattice, const std::vector<int>& bottom, bool right) {
  if (bottom.empty()) return -1;
  // Nearest the (x min, y min) edge of the bottom, or with `right` the (x max, y min) edge (2D:
  // the bottom's ends).
  const auto key = [&](int n) {
    const Vec<dim>& x = lattice.node_position[std::size_t(n)];
    const double y = dim == 3 ? x[1] : 0.0;
    return right ? y - x[0] : x[0] + y;
  };
  return *std::min_element(bottom.begin(), bottom.end(),
                           [&](int a, int b) { return key(a) < key(b); });
}

template <int dim>
double smallest_relative_facet(const LatticeGeometry<dim>& lattice) {
  if (lattice.bond_area.empty()) return 0;
  const double smallest = *std::min_element(lattice.bond_area.begin(), lattice.bond_area.end());
  const double mean = mean_bond_length(lattice);
  return dim == 2 ? smallest / lattice.thickness / mean : smallest / (mean * mean);
}

template int corner_node<2>(const LatticeGeometry<2>&, const std::vector<int>&, bool);
template int corner_node<3>(const LatticeGeometry<3>&, const std::vector<int>&, bool);
template double smallest_relative_facet<2>(const LatticeGeometry<2>&);
template double smallest_relative_facet<3>(const LatticeGeometry<3>&);

template <int dim>
double mean_bond_length(const LatticeGeometry<dim>& lattice) {
  if (lattice.bond_length.empty()) return 0;
  return std::accumulate(lattice.bond_length.begin(), lattice.bond_length.end(), 0.0) /
         double(lattice.bond_length.size());
}

template double mean_bond_length<2>(const LatticeGeometry<2>&);
template double mean_bond_length<3>(const LatticeGeometry<3>&);

}  // namespace forcechain::mesh
