#include "mesh/composite_mesh.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "mesh/phase_labelling.h"

namespace forcechain::mesh {

template <>
double SimplexMesh<2>::cell_volume(std::size_t c) const {
  const Vec<2>& a = vertex[std::size_t(cell[c][0])];
  const Vec<2>& b = vertex[std::size_t(cell[c][1])];
  const Vec<2>& d = vertex[std::size_t(cell[c][2])];
  return 0.5 * std::abs((b - a)[0] * (d - a)[1] - (b - a)[1] * (d - a)[0]);
}

template <>
double SimplexMesh<2>::phase_volume(NodePhase phase) const {
  double sum = 0;
  for (std::size_t c = 0; c < cells(); ++c)
    if (cell_phase[c] == phase) sum += cell_volume(c);
  return sum;
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: the bridges' sides cross the particles' outlines and each other; CGAL
// inserts the crossings (constructed in double precision).
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;

double cross(const Vec<2>& a, const Vec<2>& b) { return a[0] * b[1] - a[1] * b[0]; }

/// Items (by bounding box) in square bins over the box: the candidates near a point.
class BinGrid {
 public:
  BinGrid(const Box<2>& box, double bin) : origin_(box.min), bin_(bin) {
    for (int d = 0; d < 2; ++d)
      n_[d] = std::clamp<long>(long(std::ceil(box.extent()[d] / bin)), 1, 4096);
    bins_.resize(std::size_t(n_[0] * n_[1]));
  }
  void insert(int item, const Vec<2>& lo, const Vec<2>& hi) {
    for (long j = index(lo[1], 1); j <= index(hi[1], 1); ++j)
      for (long i = index(lo[0], 0); i <= index(hi[0], 0); ++i)
        bins_[std::size_t(j * n_[0] + i)].push_back(item);
  }
  const std::vector<int>& at(const Vec<2>& x) const {
    return bins_[std::size_t(index(x[1], 1) * n_[0] + index(x[0], 0))];
  }

 private:
  long index(double v, int d) const {
    return std::clamp<long>(long(std::floor((v - origin_[d]) / bin_)), 0, n_[d] - 1);
  }
  Vec<2> origin_;
  double bin_;
  std::array<long, 2> n_{};
  std::vector<std::vector<int>> bins_;
};

/// A particle's outline: the regular n-gon of the disk's area, its first vertex at angle 0.
struct Outline {
  Vec<2> center;
  double radius = 0;  // of the disk
  double vertex_radius = 0;
  double inner_radius = 0;  // of the polygon's inscribed circle
  int segments = 0;
  Vec<2> vertex(int k) const {
    const double angle = 2 * M_PI * double(k % segments) / segments;
    return center + vertex_radius * Vec<2>(std::cos(angle), std::sin(angle));
  }
  bool contains(const Vec<2>& x) const {
    const Vec<2> d = x - center;
    const double r = d.norm();
    if (r >= vertex_radius) return false;
    if (r <= inner_radius) return true;
    double angle = std::atan2(d[1], d[0]);
    if (angle < 0) angle += 2 * M_PI;
    const int k = std::min(segments - 1, int(angle / (2 * M_PI / segments)));
    return cross(vertex(k + 1) - vertex(k), x - vertex(k)) >= 0;
  }
};

/// The segment [a, b] clipped to the box (Liang–Barsky); false if nothing is left.
bool clip_to_box(Vec<2>& a, Vec<2>& b, const Box<2>& box) {
  double t0 = 0, t1 = 1;
  const Vec<2> d = b - a;
  for (int k = 0; k < 2; ++k) {
    for (const auto& [p, q] : {std::pair{-d[k], a[k] - box.min[k]}, {d[k], box.max[k] - a[k]}}) {
      if (p == 0) {
        if (q < 0) return false;
        continue;
      }
      const double t = q / p;
      if (p < 0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
    }
  }
  if (t0 >= t1) return false;
  // Unclipped ends stay bit for bit (a + 1·(b − a) need not be b): neighbouring outline
  // edges must share their vertices exactly.
  const Vec<2> start = t0 > 0 ? Vec<2>(a + t0 * d) : a;
  if (t1 < 1) b = a + t1 * d;
  a = start;
  return (b - a).norm() > 0;
}

struct Bridge {
  Vec<2> start, axis, normal;
  double length = 0, half_width = 0;
  bool contains(const Vec<2>& x) const {
    const Vec<2> d = x - start;
    const double s = d.dot(axis);
    return s >= 0 && s <= length && std::abs(d.dot(normal)) <= half_width;
  }
};

}  // namespace

SimplexMesh<2> build_composite_mesh(const Packing<2>& packing, const Box<2>& box,
                                    const std::vector<std::array<int, 2>>& bridge_pairs,
                                    double width_factor, const Vec<2>& anchor,
                                    const CompositeMeshParameters& p,
                                    CompositeMeshReport* report_out) {
  require_input(
      p.cell_size > 0 && std::isfinite(p.cell_size),
      "composite mesh: the cell size must be positive (got " + std::to_string(p.cell_size) + " m)");
  require_input(box.extent().minCoeff() > 0, "composite mesh: the box is empty");
  const double h = p.cell_size;
  CompositeMeshReport report;

  // Outlines of the particles that reach the box.
  std::vector<Outline> outline(packing.size());
  double r_max = 0;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    Outline& o = outline[i];
    o.center = packing.center[i];
    o.radius = packing.radius[i];
    if (!(o.radius > 0) || !box.contains(o.center, o.radius)) continue;
    o.segments = std::max(p.min_circle_segments, int(std::ceil(2 * M_PI * o.radius / h)));
    const double step = 2 * M_PI / o.segments;
    // n R'² sin(2π/n)/2 = π R²: the polygon holds the disk's area.
    o.vertex_radius = o.radius * std::sqrt(step / std::sin(step));
    o.inner_radius = o.vertex_radius * std::cos(0.5 * step);
    r_max = std::max(r_max, o.vertex_radius);
  }
  std::vector<Bridge> bridges;
  bridges.reserve(bridge_pairs.size());
  for (const auto& [i, j] : bridge_pairs) {
    Bridge b;
    b.start = packing.center[std::size_t(i)];
    const Vec<2> d = packing.center[std::size_t(j)] - b.start;
    b.length = d.norm();
    if (!(b.length > 0)) continue;
    b.axis = d / b.length;
    b.normal = Vec<2>(-b.axis[1], b.axis[0]);
    b.half_width =
        width_factor * std::min(packing.radius[std::size_t(i)], packing.radius[std::size_t(j)]);
    bridges.push_back(b);
  }

  // Constraints: the box, the outlines and the bridges' two sides between the outlines. A
  // side runs from half a cell inside one polygon's inscribed circle to the same inside the
  // other's: it closes on the polygons and crosses their edges at a clear angle, away from
  // their vertices (a side ending on an edge would leave a sliver that Delaunay refinement
  // splits without end in floating point).
  CDT cdt;
  const auto insert = [&](Vec<2> a, Vec<2> b) {
    if (!clip_to_box(a, b, box)) return;
    cdt.insert_constraint(K::Point_2(a[0], a[1]), K::Point_2(b[0], b[1]));
  };
  const Vec<2> corners[4] = {box.min, {box.max[0], box.min[1]}, box.max, {box.min[0], box.max[1]}};
  for (int k = 0; k < 4; ++k)
    cdt.insert_constraint(K::Point_2(corners[k][0], corners[k][1]),
                          K::Point_2(corners[(k + 1) % 4][0], corners[(k + 1) % 4][1]));
  for (const Outline& o : outline)
    for (int k = 0; k < o.segments; ++k) insert(o.vertex(k), o.vertex(k + 1));
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const Bridge& b = bridges[k];
    if (!(b.half_width > 0)) continue;
    const auto& [i, j] = bridge_pairs[k];
    const auto reach = [&](int particle) {
      const double inner = outline[std::size_t(particle)].inner_radius;
      const double rho = inner - std::min(0.5 * h, 0.25 * inner);
      return rho > b.half_width ? std::sqrt(rho * rho - b.half_width * b.half_width) : 0.0;
    };
    const double s0 = reach(i), s1 = b.length - reach(j);
    if (s1 <= s0) continue;  // the particles' outlines cover the bridge's sides
    for (double side : {-1.0, 1.0})
      insert(b.start + s0 * b.axis + side * b.half_width * b.normal,
             b.start + s1 * b.axis + side * b.half_width * b.normal);
  }

  // Delaunay refinement, step by step so that a runaway (a sliver feature the size bound
  // cannot resolve) stops with figures instead of filling the memory.
  Mesher mesher(cdt, Criteria(p.shape_bound, h));
  mesher.init();
  while (!mesher.is_refinement_done()) {
    mesher.step_by_step_refine_mesh();
    if (cdt.number_of_vertices() > p.max_vertices) {
      std::ostringstream s;
      s << "composite mesh: Delaunay refinement passed " << p.max_vertices
        << " vertices at cell size " << h << " m over a " << box.extent()[0] << " × "
        << box.extent()[1] << " m box (" << packing.size() << " particles, " << bridges.size()
        << " bridges): raise the cell size";
      throw NumericalError(s.str());
    }
  }

  // Label the triangles by their centroids.
  BinGrid particle_bins(box, std::max(2 * r_max, 1e-6 * box.extent().maxCoeff()));
  for (std::size_t i = 0; i < outline.size(); ++i)
    if (outline[i].segments > 0)
      particle_bins.insert(int(i), outline[i].center - Vec<2>::Constant(outline[i].vertex_radius),
                           outline[i].center + Vec<2>::Constant(outline[i].vertex_radius));
  BinGrid bridge_bins(box, std::max(2 * r_max, 1e-6 * box.extent().maxCoeff()));
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const Bridge& b = bridges[k];
    const Vec<2> end = b.start + b.length * b.axis;
    const Vec<2> pad = b.half_width * b.normal.cwiseAbs();
    bridge_bins.insert(int(k), b.start.cwiseMin(end) - pad, b.start.cwiseMax(end) + pad);
  }
  std::map<CDT::Vertex_handle, int> vertex_index;
  std::vector<Vec<2>> vertices;
  std::vector<std::array<int, 3>> cells;
  std::vector<NodePhase> phases;
  std::vector<int> particles, bridge_of_cell;
  std::vector<bool> contact;
  double particle_area = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<Vec<2>, 3> x;
    for (int k = 0; k < 3; ++k) x[k] = Vec<2>(f->vertex(k)->point().x(), f->vertex(k)->point().y());
    const Vec<2> centroid = (x[0] + x[1] + x[2]) / 3.0;
    int particle = -1, containing = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int i : particle_bins.at(centroid)) {
      const Outline& o = outline[std::size_t(i)];
      if (!o.contains(centroid)) continue;
      ++containing;
      const double power = (centroid - o.center).squaredNorm() - o.radius * o.radius;
      if (power < best) {
        best = power;
        particle = i;
      }
    }
    int bridge = -1;
    if (particle < 0)
      for (int k : bridge_bins.at(centroid))
        if (bridges[std::size_t(k)].contains(centroid)) {
          bridge = k;
          break;
        }
    if (particle < 0 && bridge < 0) continue;  // a pore
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) {
      const auto [it, inserted] = vertex_index.emplace(f->vertex(k), int(vertices.size()));
      if (inserted) vertices.push_back(x[k]);
      c[k] = it->second;
    }
    cells.push_back(c);
    phases.push_back(particle >= 0 ? NodePhase::particle : NodePhase::matrix);
    contact.push_back(containing > 1);
    particles.push_back(particle);
    bridge_of_cell.push_back(bridge);
    if (particle >= 0) particle_area += 0.5 * std::abs(cross(x[1] - x[0], x[2] - x[0]));
  }
  double exact_particle_area = 0;
  for (std::size_t i = 0; i < packing.size(); ++i)
    if (outline[i].segments > 0)
      exact_particle_area += disk_box_intersection_area(packing.center[i], packing.radius[i], box);
  report.particle_volume_error =
      exact_particle_area > 0 ? particle_area / exact_particle_area - 1 : 0.0;
  require_input(!cells.empty(), "composite mesh: no particle or matrix in the box");

  // Keep the piece edge-connected to the cell nearest to the anchor (union–find over edges).
  std::vector<int> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int a) {
    while (parent[std::size_t(a)] != a)
      a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
    return a;
  };
  {
    std::map<std::pair<int, int>, int> edge_cell;
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (int k = 0; k < 3; ++k) {
        const int a = cells[c][std::size_t(k)], b = cells[c][std::size_t((k + 1) % 3)];
        const auto [it, inserted] = edge_cell.emplace(std::minmax(a, b), int(c));
        if (!inserted) parent[std::size_t(find(int(c)))] = find(it->second);
      }
  }
  std::size_t nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const Vec<2> centroid =
        (vertices[std::size_t(cells[c][0])] + vertices[std::size_t(cells[c][1])] +
         vertices[std::size_t(cells[c][2])]) /
        3.0;
    const double distance = (centroid - anchor).norm();
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = c;
    }
  }
  const int kept_root = find(int(nearest));

  SimplexMesh<2> mesh;
  mesh.box = box;
  std::vector<int> new_vertex(vertices.size(), -1);
  double min_angle = M_PI;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    std::array<Vec<2>, 3> x;
    for (int k = 0; k < 3; ++k) x[std::size_t(k)] = vertices[std::size_t(cells[c][std::size_t(k)])];
    const double area = 0.5 * std::abs(cross(x[1] - x[0], x[2] - x[0]));
    if (find(int(c)) != kept_root) {
      ++report.removed_cells;
      report.removed_volume += area;
      continue;
    }
    std::array<int, 3> kept;
    for (int k = 0; k < 3; ++k) {
      int& v = new_vertex[std::size_t(cells[c][std::size_t(k)])];
      if (v < 0) {
        v = int(mesh.vertex.size());
        mesh.vertex.push_back(x[std::size_t(k)]);
      }
      kept[std::size_t(k)] = v;
    }
    if (cross(x[1] - x[0], x[2] - x[0]) < 0) std::swap(kept[1], kept[2]);
    for (int k = 0; k < 3; ++k) {
      const Vec<2> u = x[std::size_t((k + 1) % 3)] - x[std::size_t(k)];
      const Vec<2> v = x[std::size_t((k + 2) % 3)] - x[std::size_t(k)];
      min_angle =
          std::min(min_angle, std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)));
    }
    mesh.cell.push_back(kept);
    mesh.cell_phase.push_back(phases[c]);
    mesh.cell_particle.push_back(particles[c]);
    mesh.cell_bridge.push_back(bridge_of_cell[c]);
    mesh.cell_is_contact.push_back(contact[c]);
    if (contact[c]) {
      ++report.contact_cells;
      report.contact_volume += area;
    }
    if (phases[c] == NodePhase::particle) {
      ++report.particle_cells;
      report.particle_volume += area;
    } else {
      ++report.matrix_cells;
      report.matrix_volume += area;
    }
  }
  report.vertices = mesh.vertex.size();
  report.cells = mesh.cells();
  report.matrix_volume_fraction = report.matrix_volume / box.volume();
  report.min_angle = min_angle;
  if (report_out) *report_out = report;
  return mesh;
}

std::vector<Vec<2>> points_in_mesh(const SimplexMesh<2>& mesh, const std::vector<Vec<2>>& points,
                                   std::vector<int>* cell_of_point) {
  // Cells in bins of about two cells' size; a point outside every cell looks in rings of
  // bins around it until the nearest cell found is closer than the ring.
  double mean_area = 0;
  for (std::size_t c = 0; c < mesh.cells(); ++c) mean_area += mesh.cell_volume(c);
  mean_area /= std::max<std::size_t>(1, mesh.cells());
  const double bin = 2 * std::sqrt(2 * mean_area);
  BinGrid bins(mesh.box, bin);
  for (std::size_t c = 0; c < mesh.cells(); ++c) {
    Vec<2> lo = mesh.vertex[std::size_t(mesh.cell[c][0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(mesh.vertex[std::size_t(mesh.cell[c][std::size_t(k)])]);
      hi = hi.cwiseMax(mesh.vertex[std::size_t(mesh.cell[c][std::size_t(k)])]);
    }
    bins.insert(int(c), lo, hi);
  }
  const auto corner = [&](std::size_t c, int k) -> const Vec<2>& {
    return mesh.vertex[std::size_t(mesh.cell[c][std::size_t(k)])];
  };
  // Nearest point of triangle c to x (x itself when inside).
  const auto closest = [&](std::size_t c, const Vec<2>& x) {
    bool inside = true;
    for (int k = 0; k < 3; ++k)
      if (cross(corner(c, (k + 1) % 3) - corner(c, k), x - corner(c, k)) < 0) inside = false;
    if (inside) return x;
    Vec<2> best = corner(c, 0);
    for (int k = 0; k < 3; ++k) {
      const Vec<2>& a = corner(c, k);
      const Vec<2> e = corner(c, (k + 1) % 3) - a;
      const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      const Vec<2> q = a + t * e;
      if ((q - x).squaredNorm() < (best - x).squaredNorm()) best = q;
    }
    return best;
  };
  std::vector<Vec<2>> out(points.size());
  if (cell_of_point) cell_of_point->assign(points.size(), -1);
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec<2>& x = points[n];
    int best_cell = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    Vec<2> best_point = x;
    for (int ring = 0; ring < 4096 && best_distance > (ring - 1) * bin; ++ring) {
      bool any_bin = false;
      for (int dj = -ring; dj <= ring; ++dj)
        for (int di = -ring; di <= ring; ++di) {
          if (std::max(std::abs(di), std::abs(dj)) != ring) continue;
          const Vec<2> y = x + bin * Vec<2>(di, dj);
          if (!mesh.box.contains(y, bin)) continue;
          any_bin = true;
          for (int c : bins.at(y)) {
            const Vec<2> q = closest(std::size_t(c), x);
            const double distance = (q - x).norm();
            if (distance < best_distance) {
              best_distance = distance;
              best_cell = c;
              best_point = q;
            }
          }
        }
      if (!any_bin && ring > 0) break;
    }
    if (best_distance > 0 && best_cell >= 0) {
      const std::size_t c = std::size_t(best_cell);
      const Vec<2> centroid = (corner(c, 0) + corner(c, 1) + corner(c, 2)) / 3.0;
      best_point += 1e-9 * (centroid - best_point) /
                    std::max((centroid - best_point).norm(), 1e-300) *
                    std::sqrt(mesh.cell_volume(c));
    }
    out[n] = best_point;
    if (cell_of_point) (*cell_of_point)[n] = best_cell;
  }
  return out;
}

}  // namespace forcechain::mesh
