// The 3D lattice of a box (mesh/lattice_builder.h, physics.md §2 "Lattice"): random or FCC
// points, their Delaunay tetrahedralisation (CGAL) with mirror images across the faces, edges
// and corners, and the Voronoi polyhedra and facets clipped exactly to the box.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/hilbert_sort.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "mesh/lattice_builder.h"
#include "mesh/lattice_builder_detail.h"
#include "mesh/random_sequential_addition.h"

namespace forcechain::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
// Vertex info: index of the real point, −1 for a mirror image. Cell info: the tetrahedron's
// index into its circumcentres (the Voronoi vertices), computed once.
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Cb =
    CGAL::Triangulation_cell_base_with_info_3<int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;

Vec<3> vec(const Point& p) { return Vec<3>(p.x(), p.y(), p.z()); }

// ---------------------------------------------------------------------------------------
// Points.

// The two axes of the face normal to axis d, ascending.
std::array<int, 2> face_axes(int d) {
  return d == 0   ? std::array<int, 2>{1, 2}
         : d == 1 ? std::array<int, 2>{0, 2}
                  : std::array<int, 2>{0, 1};
}

std::vector<Vec<3>> random_points(const Box<3>& box, const LatticeParameters& p,
                                  RandomStream& random) {
  const Vec<3> lo = box.min, hi = box.max, extent = box.extent();
  std::array<long, 3> n;
  for (int d = 0; d < 3; ++d) n[d] = detail::edge_segments(extent[d], p.spacing);
  // The corners and the edges' points, at L/⌈L/s⌉ ≤ s as in 2D.
  std::vector<Vec<3>> edges;
  for (int k = 0; k < 8; ++k)
    edges.emplace_back(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
  for (int d = 0; d < 3; ++d) {
    const auto [u, v] = face_axes(d);
    for (int corner = 0; corner < 4; ++corner)
      for (long i = 1; i < n[d]; ++i) {
        Vec<3> x;
        x[d] = detail::edge_coordinate(lo[d], extent[d], hi[d], i, n[d]);
        x[u] = corner & 1 ? hi[u] : lo[u];
        x[v] = corner & 2 ? hi[v] : lo[v];
        edges.push_back(x);
      }
  }
  // Each face by 2D random sequential addition around its edges' points, with the rejection
  // distance s/√2: a saturated face leaves no point of its plane farther than s/√2 from its
  // nodes, and a bulk node (≥ s from them) lies at least √(s² − s²/2) = s/√2 from the plane, so
  // that only the face's nodes have cells on it. A bulk node whose cell reached the face would
  // carry the face's load without being in its set: a uniform strain, exact on a lattice of
  // facet springs with α = 1, would not be its equilibrium.
  const double face_spacing = p.spacing / std::sqrt(2.0);
  double closest_edge_points = p.spacing;  // L/⌈L/s⌉ ≤ s along each axis
  for (int d = 0; d < 3; ++d) closest_edge_points = std::min(closest_edge_points, extent[d] / n[d]);
  std::vector<Vec<3>> boundary = edges;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const auto [u, v] = face_axes(d);
      const double plane = side == 0 ? lo[d] : hi[d];
      Box<2> face;
      face.min = Vec<2>(lo[u], lo[v]);
      face.max = Vec<2>(hi[u], hi[v]);
      RandomSequentialAddition<2> rsa(face, face_spacing, {n[u], n[v]}, closest_edge_points);
      std::size_t seeds = 0;
      for (const auto& x : edges)
        if (x[d] == plane) {
          rsa.force_insert(Vec<2>(x[u], x[v]));
          ++seeds;
        }
      // Saturated whatever the bulk's stopping rule: a hole wider than s/√2 would let a bulk
      // cell reach the face (a face is 2D and small: this costs little).
      rsa.fill(std::max<std::size_t>(p.max_consecutive_failures, 100000), random);
      for (std::size_t k = seeds; k < rsa.points().size(); ++k) {
        Vec<3> x;
        x[d] = plane;
        x[u] = rsa.points()[k][0];
        x[v] = rsa.points()[k][1];
        boundary.push_back(x);
      }
    }
  RandomSequentialAddition<3> rsa(box, p.spacing, n, face_spacing);  // the faces' are closest
  for (const auto& x : boundary) rsa.force_insert(x);
  rsa.fill(p.max_consecutive_failures, random);
  return rsa.points();
}

// Face-centred cubic sites with nearest-neighbour distance h from box.min (cube side √2 h, axes
// along x, y, z): the points (i, j, k)·h/√2 with i + j + k even, every one in the box.
std::vector<Vec<3>> fcc_points(const Box<3>& box, double h) {
  const double step = h / std::sqrt(2.0);
  const double snap = 1e-12 * h;  // a layer that reaches a face within rounding lies on it
  std::array<std::vector<double>, 3> layers;
  for (int d = 0; d < 3; ++d)
    for (long i = 0;; ++i) {
      double x = box.min[d] + double(i) * step;
      if (x > box.max[d] + snap) break;
      if (std::abs(x - box.max[d]) <= snap) x = box.max[d];
      layers[d].push_back(x);
    }
  std::vector<Vec<3>> points;
  for (std::size_t k = 0; k < layers[2].size(); ++k)
    for (std::size_t j = 0; j < layers[1].size(); ++j)
      for (std::size_t i = (j + k) % 2; i < layers[0].size(); i += 2)
        points.emplace_back(layers[0][i], layers[1][j], layers[2][k]);
  return points;
}

// ---------------------------------------------------------------------------------------
// Voronoi polyhedra.

// The box's six planes: plane 2d is x_d = min, 2d + 1 is x_d = max.
struct BoxPlanes {
  const Box<3>& box;
  double bound(int plane) const { return plane % 2 ? box.max[plane / 2] : box.min[plane / 2]; }
  // Signed distance into the box.
  double inside(int plane, const Vec<3>& x) const {
    const int d = plane / 2;
    return plane % 2 ? box.max[d] - x[d] : x[d] - box.min[d];
  }
  // The planes x lies on exactly (bit p for plane p).
  unsigned on(const Vec<3>& x) const {
    unsigned bits = 0;
    for (int plane = 0; plane < 6; ++plane)
      if (x[plane / 2] == bound(plane)) bits |= 1u << plane;
    return bits;
  }
};

// Tolerances relative to the spacing s.
struct Tolerances {
  double snap;     // a circumcentre this close to a face lies on it (rounding: ~1e-15 s)
  double merge;    // Voronoi vertices closer than this are one
  double area;     // a facet of at most this area is a degenerate Delaunay edge, no bond
  double outside;  // a cell vertex this far outside the box: the mirror band is too narrow
};

// Every vertex of the cells: the circumcentres of the tetrahedra (key = the tetrahedron's
// index; tetrahedra with coincident circumcentres, as cospherical points give, share the lowest
// index among them), then the points where a face of a node on the box is cut by the box's
// plane, and the corner nodes themselves (keys past the tetrahedra). Each gets its index into
// cell_vertices when a face first uses it, so that the vertices are shared by the cells.
class VertexStore {
 public:
  VertexStore(std::vector<Vec<3>> centers, BoxPlanes planes)
      : centers_(std::move(centers)), planes_(planes), cluster_(centers_.size()) {
    std::iota(cluster_.begin(), cluster_.end(), 0L);
    final_.assign(centers_.size(), -1);
  }

  const Vec<3>& position(long key) const {
    return std::size_t(key) < centers_.size() ? centers_[std::size_t(key)]
                                              : extra_[std::size_t(key) - centers_.size()];
  }

  // Union of two tetrahedra's vertices; the representative is the lowest index.
  long cluster(long k) {
    while (cluster_[std::size_t(k)] != k)
      k = cluster_[std::size_t(k)] = cluster_[std::size_t(cluster_[std::size_t(k)])];
    return k;
  }
  void merge(long a, long b) {
    a = cluster(a);
    b = cluster(b);
    if (a != b) cluster_[std::size_t(std::max(a, b))] = std::min(a, b);
  }

  // Where segment (u, w) crosses the plane, computed from the lower key so that every cell
  // sharing the segment gets the same point.
  long crossing(long u, long w, int plane) {
    const long a = std::min(u, w), b = std::max(u, w);
    const auto [it, fresh] = crossings_.try_emplace({a, b, plane}, 0);
    if (!fresh) return it->second;
    const Vec<3>& p = position(a);
    const Vec<3>& q = position(b);
    const double sp = planes_.inside(plane, p), sq = planes_.inside(plane, q);
    Vec<3> x = p + sp / (sp - sq) * (q - p);
    x[plane / 2] = planes_.bound(plane);
    it->second = add(x);
    return it->second;
  }

  // A node on three planes (a box corner) is a vertex of its own cell.
  long node_vertex(int node, const Vec<3>& x) {
    const auto [it, fresh] = crossings_.try_emplace({-1 - node, -1 - node, 6}, 0);
    if (fresh) it->second = add(x);
    return it->second;
  }

  // The vertex's index into cell_vertices, appended on first use.
  int final_index(long key, std::vector<Vec<3>>& cell_vertices) {
    int& index = final_[std::size_t(key)];
    if (index < 0) {
      index = int(cell_vertices.size());
      cell_vertices.push_back(position(key));
    }
    return index;
  }

 private:
  struct KeyHash {
    std::size_t operator()(const std::array<long, 3>& k) const {
      return std::hash<long>()(k[0] * 1000003L ^ k[1] * 7L ^ k[2]);
    }
  };
  long add(const Vec<3>& x) {
    extra_.push_back(x);
    final_.push_back(-1);
    return long(centers_.size() + extra_.size() - 1);
  }

  std::vector<Vec<3>> centers_;
  BoxPlanes planes_;
  std::vector<long> cluster_;
  std::vector<Vec<3>> extra_;
  std::vector<int> final_;
  std::unordered_map<std::array<long, 3>, long, KeyHash> crossings_;
};

// Area vector (area × unit normal, right-handed with the order) of a polygon, from its first
// vertex: exact for a planar polygon, and its sum over a closed surface vanishes.
Vec<3> area_vector(const std::vector<long>& keys, const VertexStore& store) {
  Vec<3> twice = Vec<3>::Zero();
  const Vec<3>& origin = store.position(keys[0]);
  for (std::size_t k = 1; k + 1 < keys.size(); ++k)
    twice += (store.position(keys[k]) - origin).cross(store.position(keys[k + 1]) - origin);
  return 0.5 * twice;
}

// Sutherland–Hodgman: the part of the polygon inside the plane.
void clip(std::vector<long>& keys, int plane, VertexStore& store, const BoxPlanes& planes,
          double snap, std::vector<long>& scratch) {
  const auto side = [&](long key) {
    const double s = planes.inside(plane, store.position(key));
    return s > snap ? 1 : s < -snap ? -1 : 0;
  };
  if (std::all_of(keys.begin(), keys.end(), [&](long k) { return side(k) >= 0; })) return;
  scratch.clear();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const long u = keys[k], w = keys[(k + 1) % keys.size()];
    const int su = side(u), sw = side(w);
    if (su >= 0) scratch.push_back(u);
    if (su * sw < 0) scratch.push_back(store.crossing(u, w, plane));
  }
  keys.swap(scratch);
}

// The face in a canonical form: counter-clockwise about `outward`, starting at its lowest key,
// vertices closer than the merge tolerance to the previous one dropped. The same polygon gives
// the same face from either cell. False if it is degenerate (under three vertices, or an area
// within the tolerance); `area` returns the area vector.
bool canonical_face(std::vector<long>& keys, const Vec<3>& outward, const VertexStore& store,
                    const Tolerances& tol, std::vector<long>& scratch, Vec<3>& area) {
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  while (keys.size() > 1 && keys.back() == keys.front()) keys.pop_back();
  if (keys.size() < 3) return false;
  if (area_vector(keys, store).dot(outward) < 0) std::reverse(keys.begin(), keys.end());
  std::rotate(keys.begin(), std::min_element(keys.begin(), keys.end()), keys.end());
  scratch.clear();
  const double merge2 = tol.merge * tol.merge;
  for (long key : keys)
    if (scratch.empty() ||
        (store.position(key) - store.position(scratch.back())).squaredNorm() > merge2)
      scratch.push_back(key);
  while (scratch.size() > 1 &&
         (store.position(scratch.back()) - store.position(scratch.front())).squaredNorm() <= merge2)
    scratch.pop_back();
  keys.swap(scratch);
  if (keys.size() < 3) return false;
  area = area_vector(keys, store);
  if (area.norm() <= tol.area) return false;
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      if (keys[i] == keys[j]) {
        std::ostringstream s;
        s << "lattice: a Voronoi facet of area " << area.norm() << " m² passes twice through "
          << "the vertex at (" << store.position(keys[i]).transpose() << ")";
        throw NumericalError(s.str());
      }
  return true;
}

// The facet's centroid and its second-moment tensor ∫ r⊗r dA about it (global frame), by a fan
// of triangles from its first vertex: ∫_T x⊗x dA = A/12 (Σ v_i⊗v_i + (Σ v_i)⊗(Σ v_i)).
void facet_moments(const std::vector<long>& keys, const VertexStore& store, const Vec<3>& area,
                   Vec<3>& centroid, Mat<3>& second_moment) {
  const Vec<3> normal = area.normalized();
  const Vec<3>& origin = store.position(keys[0]);
  double total = 0;
  Vec<3> moment = Vec<3>::Zero();
  for (std::size_t k = 1; k + 1 < keys.size(); ++k) {
    const Vec<3> p = store.position(keys[k]) - origin, q = store.position(keys[k + 1]) - origin;
    const double a = 0.5 * p.cross(q).dot(normal);
    total += a;
    moment += a * (p + q) / 3;
  }
  const Vec<3> c = moment / total;
  centroid = origin + c;
  second_moment.setZero();
  for (std::size_t k = 1; k + 1 < keys.size(); ++k) {
    const Vec<3> p = store.position(keys[k]) - origin, q = store.position(keys[k + 1]) - origin;
    const double a = 0.5 * p.cross(q).dot(normal);
    const Vec<3> v0 = -c, v1 = p - c, v2 = q - c, sum = v0 + v1 + v2;
    second_moment +=
        a / 12 *
        (v0 * v0.transpose() + v1 * v1.transpose() + v2 * v2.transpose() + sum * sum.transpose());
  }
}

// The smaller principal value of a facet's second moment in its plane.
double smaller_in_plane_moment(const Mat<3>& second_moment, const Vec<3>& normal) {
  const Vec<3> n = normal.normalized();
  const Vec<3> helper = std::abs(n[0]) < 0.9 ? Vec<3>::UnitX() : Vec<3>::UnitY();
  const Vec<3> e1 = n.cross(helper).normalized(), e2 = n.cross(e1);
  const double a = e1.dot(second_moment * e1), b = e1.dot(second_moment * e2),
               d = e2.dot(second_moment * e2);
  return 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
}

// A cell's faces as lists of vertex keys, one buffer for all (no allocation per node).
struct FaceList {
  std::vector<long> keys;
  std::vector<std::size_t> start{0};
  void clear() {
    keys.clear();
    start.assign(1, 0);
  }
  void add(const std::vector<long>& face) {
    keys.insert(keys.end(), face.begin(), face.end());
    start.push_back(keys.size());
  }
  std::size_t size() const { return start.size() - 1; }
  const long* begin(std::size_t f) const { return keys.data() + start[f]; }
  const long* end(std::size_t f) const { return keys.data() + start[f + 1]; }
};

// The cap of a node on a box plane: the polygon of its cell's vertices on the plane, counter-
// clockwise seen from outside the box.
// The vertices are those of the first `facets` faces (the cell's faces off the box) on the
// plane, and `extra_vertex` if any (a corner node, which no such face reaches).
bool cap_face(const FaceList& faces, std::size_t facets, int plane, long extra_vertex,
              const BoxPlanes& planes, const VertexStore& store, const Tolerances& tol,
              std::vector<long>& keys, std::vector<long>& scratch) {
  const int d = plane / 2;
  const double bound = planes.bound(plane);
  keys.clear();
  for (std::size_t f = 0; f < facets; ++f)
    for (const long* key = faces.begin(f); key != faces.end(f); ++key)
      if (store.position(*key)[d] == bound) keys.push_back(*key);
  if (extra_vertex >= 0) keys.push_back(extra_vertex);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.size() < 3) return false;
  // In-plane axes (u, v) with u × v the outward normal: +e_d on a max face, −e_d on a min face.
  int u = (d + 1) % 3, v = (d + 2) % 3;
  if (plane % 2 == 0) std::swap(u, v);
  Vec<3> mean = Vec<3>::Zero();
  for (long key : keys) mean += store.position(key);
  mean /= double(keys.size());
  std::vector<std::pair<double, long>> by_angle;
  for (long key : keys) {
    const Vec<3> r = store.position(key) - mean;
    by_angle.emplace_back(std::atan2(r[v], r[u]), key);
  }
  std::sort(by_angle.begin(), by_angle.end());
  for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = by_angle[k].second;
  Vec<3> outward = Vec<3>::Zero();
  outward[d] = plane % 2 ? 1 : -1;
  Vec<3> area;
  return canonical_face(keys, outward, store, tol, scratch, area);
}

struct FacetCounts {
  std::size_t degenerate_edges = 0;  // Delaunay edges between real nodes whose facet vanished
};

struct BondRecord {
  int b;
  double length, area, inertia;
  Vec<3> center;
  Mat<3> second_moment;
};

// Triangulates the real points and their mirror images within `band` of the faces and fills
// the Voronoi measures. Returns false if the band was too narrow (a cell not bounded, or
// reaching outside the box), so that the caller widens it.
bool triangulate(const std::vector<Vec<3>>& points, const Box<3>& box, double spacing, double band,
                 LatticeGeometry<3>& lattice, FacetCounts& counts) {
  const BoxPlanes planes{box};
  const double on_face = 1e-9 * spacing;  // a point on a face is its own mirror image
  const Tolerances tol{1e-10 * spacing, 1e-12 * spacing, 1e-12 * spacing * spacing, 1e-9 * spacing};
  std::vector<std::pair<Point, int>> sites;
  sites.reserve(points.size() + points.size() / 4);
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec<3>& x = points[n];
    sites.emplace_back(Point(x[0], x[1], x[2]), int(n));
    // Per axis: no reflection, across the low face or across the high face; several → the
    // images across the edges and corners.
    std::array<std::array<bool, 2>, 3> use{};
    std::array<std::array<double, 2>, 3> image;
    bool any = false;
    for (int d = 0; d < 3; ++d) {
      const double dlo = x[d] - box.min[d], dhi = box.max[d] - x[d];
      use[d][0] = dlo > on_face && dlo < band;
      use[d][1] = dhi > on_face && dhi < band;
      image[d] = {2 * box.min[d] - x[d], 2 * box.max[d] - x[d]};
      any = any || use[d][0] || use[d][1];
    }
    if (!any) continue;
    for (int sx = -1; sx < 2; ++sx)
      for (int sy = -1; sy < 2; ++sy)
        for (int sz = -1; sz < 2; ++sz) {
          const std::array<int, 3> s{sx, sy, sz};
          bool usable = !(sx < 0 && sy < 0 && sz < 0);
          Vec<3> y = x;
          for (int d = 0; d < 3 && usable; ++d)
            if (s[d] >= 0) {
              usable = use[d][std::size_t(s[d])];
              y[d] = image[d][std::size_t(s[d])];
            }
          if (usable) sites.emplace_back(Point(y[0], y[1], y[2]), -1);
        }
  }
  Delaunay dt(sites.begin(), sites.end());  // spatially sorted insertion

  // The Voronoi vertices, those within rounding of a face put on it; coincident ones merged.
  std::vector<Vec<3>> centers;
  centers.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    c->info() = int(centers.size());
    Vec<3> x = vec(dt.dual(c));
    for (int plane = 0; plane < 6; ++plane)
      if (std::abs(planes.inside(plane, x)) <= tol.snap) x[plane / 2] = planes.bound(plane);
    centers.push_back(x);
  }
  VertexStore store(std::move(centers), planes);
  const double merge2 = tol.merge * tol.merge;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      const auto nb = c->neighbor(i);
      if (dt.is_infinite(nb) || nb->info() < c->info()) continue;
      if ((store.position(c->info()) - store.position(nb->info())).squaredNorm() <= merge2)
        store.merge(c->info(), nb->info());
    }

  const std::size_t n_nodes = points.size();
  std::vector<Delaunay::Vertex_handle> vertex(n_nodes);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() >= 0) vertex[std::size_t(v->info())] = v;

  lattice.node_volume.assign(n_nodes, 0.0);
  lattice.node_cell_faces.assign(n_nodes, {});
  lattice.cell_vertices.clear();
  lattice.bond_nodes.clear();
  lattice.bond_length.clear();
  lattice.bond_area.clear();
  lattice.bond_facet_center.clear();
  lattice.bond_facet_inertia.clear();
  lattice.bond_facet_second_moment.clear();
  // A hint, not a bound (measured 7.3 bonds per node in a saturated cube): reserved memory that
  // is never written costs nothing, a reallocation copies and touches it all again.
  const std::size_t bonds_hint = 8 * n_nodes;
  lattice.bond_nodes.reserve(bonds_hint);
  for (auto* v : {&lattice.bond_length, &lattice.bond_area, &lattice.bond_facet_inertia})
    v->reserve(bonds_hint);
  lattice.bond_facet_center.reserve(bonds_hint);
  lattice.bond_facet_second_moment.reserve(bonds_hint);
  lattice.cell_vertices.reserve(7 * n_nodes);
  counts = {};

  std::vector<Delaunay::Edge> edges;
  FaceList faces;
  std::vector<long> keys, scratch, clip_scratch;
  std::vector<BondRecord> around;
  double total = 0;
  for (std::size_t a = 0; a < n_nodes; ++a) {
    const auto v = vertex[a];
    const Vec<3>& xa = points[a];
    const unsigned on_a = planes.on(xa);
    edges.clear();
    dt.incident_edges(v, std::back_inserter(edges));
    faces.clear();
    around.clear();
    double volume = 0;
    for (const auto& e : edges) {
      const auto w =
          e.first->vertex(e.second) == v ? e.first->vertex(e.third) : e.first->vertex(e.second);
      if (dt.is_infinite(w)) return false;  // a's cell is not bounded
      const int b = w->info();
      const Vec<3> xb = vec(w->point());
      // The facet: the circumcentres of the tetrahedra around the edge, in order.
      keys.clear();
      auto c = dt.incident_cells(e), done = c;
      do {
        if (dt.is_infinite(c)) return false;
        keys.push_back(store.cluster(c->info()));
      } while (++c != done);
      // A node on a face has a cell symmetric about it: cut it there (for a bond, at the faces
      // of either node, so that both cells get the same facet).
      const unsigned cut = b >= 0 ? on_a | planes.on(xb) : on_a;
      for (int plane = 0; plane < 6; ++plane)
        if (cut & (1u << plane)) clip(keys, plane, store, planes, tol.snap, clip_scratch);
      // Oriented from the lower node to the higher (or to the image), the same from both.
      const bool from_a = b < 0 || b > int(a);
      const Vec<3> outward = from_a ? Vec<3>(xb - xa) : Vec<3>(xa - xb);
      Vec<3> area;
      if (!canonical_face(keys, outward, store, tol, scratch, area)) {
        if (b > int(a)) ++counts.degenerate_edges;
        continue;
      }
      if (!from_a) std::reverse(keys.begin(), keys.end());
      const double length = (xb - xa).norm();
      volume += area.norm() * length / 6;  // the pyramid on the face, height L/2
      if (b > int(a)) {
        BondRecord r{b, length, area.norm(), 0, Vec<3>::Zero(), Mat<3>::Zero()};
        facet_moments(keys, store, area, r.center, r.second_moment);
        r.inertia = smaller_in_plane_moment(r.second_moment, area);
        around.push_back(r);
      }
      faces.add(keys);
    }
    // The cell's faces on the box planes through the node (pyramids of zero height).
    const int n_planes = __builtin_popcount(on_a);
    const long corner = n_planes == 3 ? store.node_vertex(int(a), xa) : -1;
    const std::size_t facets = faces.size();
    for (int plane = 0; plane < 6; ++plane)
      if ((on_a & (1u << plane)) &&
          cap_face(faces, facets, plane, corner, planes, store, tol, keys, scratch))
        faces.add(keys);
    // Every vertex in the box: else the band left a cell unbounded by images.
    for (long key : faces.keys)
      for (int plane = 0; plane < 6; ++plane)
        if (planes.inside(plane, store.position(key)) < -tol.outside) return false;

    auto& stream = lattice.node_cell_faces[a];
    stream.reserve(1 + faces.size() + faces.keys.size());
    stream.push_back(int(faces.size()));
    for (std::size_t f = 0; f < faces.size(); ++f) {
      stream.push_back(int(faces.end(f) - faces.begin(f)));
      for (const long* key = faces.begin(f); key != faces.end(f); ++key)
        stream.push_back(store.final_index(*key, lattice.cell_vertices));
    }
    lattice.node_volume[a] = volume;
    total += volume;
    std::sort(around.begin(), around.end(),
              [](const BondRecord& x, const BondRecord& y) { return x.b < y.b; });
    for (const BondRecord& r : around) {
      lattice.bond_nodes.push_back({int(a), r.b});
      lattice.bond_length.push_back(r.length);
      lattice.bond_area.push_back(r.area);
      lattice.bond_facet_center.push_back(r.center);
      lattice.bond_facet_inertia.push_back(r.inertia);
      lattice.bond_facet_second_moment.push_back(r.second_moment);
    }
  }
  lattice.domain_volume = 0;
  lattice.domain_volume_error = total / box.volume() - 1;
  if (std::abs(lattice.domain_volume_error) > 1e-9) return false;
  const std::size_t n_bonds = lattice.bonds();
  lattice.bond_kind.assign(n_bonds, BondKind::matrix);
  lattice.bond_is_contact.assign(n_bonds, false);
  return true;
}

}  // namespace

template <>
LatticeGeometry<3> build_lattice<3>(const Box<3>& box, const LatticeParameters& p,
                                    RandomStream& random, const Reporter& reporter) {
  const auto start = std::chrono::steady_clock::now();
  detail::check_parameters(box, p);
  require_input(p.type != LatticeType::triangular,
                "lattice: \"Type\" = triangular is a 2D lattice; in 3D the regular lattice is fcc");
  require_input(p.shape == LatticeShape::box,
                "lattice: \"Shape\" must be box in 3D (the hole and the disk are 2D shapes)");
  require_input(p.solid == nullptr,
                "lattice: a lattice conforming to the pores is 2D only (3D lattices are cut)");
  std::vector<Vec<3>> points =
      p.type == LatticeType::random ? random_points(box, p, random) : fcc_points(box, p.spacing);
  // A point within rounding of a face lies on it: it is then not mirrored across it, and its
  // cell is cut there.
  for (auto& x : points)
    for (int d = 0; d < 3; ++d) {
      if (std::abs(x[d] - box.min[d]) <= 1e-9 * p.spacing) x[d] = box.min[d];
      if (std::abs(x[d] - box.max[d]) <= 1e-9 * p.spacing) x[d] = box.max[d];
    }
  const double t_points = detail::seconds_since(start);

  // Hilbert order: neighbours in space are neighbours in memory (assembly, solver bandwidth).
  {
    std::vector<Point> sorted;
    sorted.reserve(points.size());
    for (const auto& x : points) sorted.emplace_back(x[0], x[1], x[2]);
    CGAL::hilbert_sort(sorted.begin(), sorted.end());
    for (std::size_t n = 0; n < points.size(); ++n) points[n] = vec(sorted[n]);
  }

  LatticeGeometry<3> lattice;
  lattice.box = box;
  lattice.thickness = 1;
  // Mirror band: the cells of a saturated lattice (and of the FCC one) reach less than one
  // spacing from their node; an unsaturated one can have larger holes, so widen until every
  // cell is bounded inside the box. A band wider than the box mirrors every point.
  const double band_max = box.extent().maxCoeff() + 2 * p.spacing;
  double band = std::min(2 * p.spacing, band_max);
  FacetCounts counts;
  while (!triangulate(points, box, p.spacing, band, lattice, counts)) {
    if (band >= band_max)
      throw NumericalError(
          "lattice: the Voronoi cells do not tile the box even with every point mirrored");
    band = std::min(2 * band, band_max);
  }
  detail::set_matrix_nodes(lattice, std::move(points));
  const std::size_t n = lattice.nodes();
  lattice.node_cell.assign(n, {});
  for (std::size_t a = 0; a < n; ++a)
    if (!(lattice.node_volume[a] > 0)) {
      std::ostringstream s;
      s << "lattice: the cell of node " << a << " at (" << lattice.node_position[a].transpose()
        << ") has volume " << lattice.node_volume[a] << " m³";
      throw NumericalError(s.str());
    }
  detail::fill_box_sets(lattice, p.spacing);
  std::ostringstream extra;
  extra << " (" << counts.degenerate_edges << " degenerate Delaunay edges left out)";
  detail::report_lattice(reporter, p, lattice, t_points, detail::seconds_since(start), extra.str());
  return lattice;
}

}  // namespace forcechain::mesh
