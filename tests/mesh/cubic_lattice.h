#pragma once
// A simple cubic lattice of a box, as the tests of the 3D phase labelling (and its benchmark)
// need it: nodes on the grid x = min + h·(i, j, k), each holding its cube of side h clipped to
// the box (halved on a face, quartered on an edge, an eighth at a corner: the cubes partition
// the box exactly), and the six neighbours bonded across the cubes' shared squares (h², also
// clipped). Independent of the Voronoi builder (mesh/lattice_builder.h): the node volumes
// here are known in closed form, which is what the labelling's figures are checked against.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/lattice_geometry.h"

namespace forcechain::mesh::test_util {

inline LatticeGeometry<3> cubic_lattice(const Box<3>& box, double h) {
  std::array<long, 3> cells{};
  for (int d = 0; d < 3; ++d) {
    cells[std::size_t(d)] = std::lround(box.extent()[d] / h);
    if (std::abs(double(cells[std::size_t(d)]) * h - box.extent()[d]) > 1e-9 * h)
      throw std::logic_error("cubic_lattice: the box is not a whole number of cells");
  }
  const long nx = cells[0] + 1, ny = cells[1] + 1, nz = cells[2] + 1;
  auto index = [&](long i, long j, long k) { return int((k * ny + j) * nx + i); };
  // The cube's extent along one axis, clipped to the box: its length and its centre.
  auto clipped = [&](long i, long n, int d, double& centre) {
    const double x = box.min[d] + double(i) * h;
    const double lo = i == 0 ? x : x - h / 2, hi = i == n - 1 ? x : x + h / 2;
    centre = 0.5 * (lo + hi);
    return hi - lo;
  };
  LatticeGeometry<3> lattice;
  lattice.box = box;
  lattice.node_position.reserve(std::size_t(nx * ny * nz));
  lattice.node_volume.reserve(std::size_t(nx * ny * nz));
  const std::array<long, 3> n = {nx, ny, nz};
  // Faces: left/right (x), bottom/top (y), front/back (z), as the continuum's box names them.
  const char* names[6] = {"left", "right", "bottom", "top", "front", "back"};
  std::array<std::vector<int>, 6> faces;
  for (long k = 0; k < nz; ++k)
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const std::array<long, 3> ijk = {i, j, k};
        Vec<3> x, centre;
        double volume = 1;
        for (int d = 0; d < 3; ++d) {
          x[d] = box.min[d] + double(ijk[std::size_t(d)]) * h;
          volume *= clipped(ijk[std::size_t(d)], n[std::size_t(d)], d, centre[d]);
        }
        lattice.node_position.push_back(x);
        lattice.node_volume.push_back(volume);
        for (int d = 0; d < 3; ++d) {
          if (ijk[std::size_t(d)] == 0) faces[std::size_t(2 * d)].push_back(index(i, j, k));
          if (ijk[std::size_t(d)] == n[std::size_t(d)] - 1)
            faces[std::size_t(2 * d + 1)].push_back(index(i, j, k));
        }
        for (int d = 0; d < 3; ++d) {
          if (ijk[std::size_t(d)] + 1 >= n[std::size_t(d)]) continue;
          std::array<long, 3> next = ijk;
          ++next[std::size_t(d)];
          const int a = index(i, j, k), b = index(next[0], next[1], next[2]);
          // The shared square, clipped along the two other axes.
          double area = 1;
          Vec<3> facet = x;
          facet[d] += h / 2;
          Mat<3> second_moment = Mat<3>::Zero();  // ∫ r⊗r dA of a rectangle: A·side²/12
          for (int e = 0; e < 3; ++e) {
            if (e == d) continue;
            const double side = clipped(ijk[std::size_t(e)], n[std::size_t(e)], e, facet[e]);
            area *= side;
            second_moment(e, e) = side * side / 12;
          }
          second_moment *= area;
          double smaller = std::numeric_limits<double>::infinity();
          for (int e = 0; e < 3; ++e)
            if (e != d) smaller = std::min(smaller, second_moment(e, e));
          lattice.bond_nodes.push_back({a, b});
          lattice.bond_length.push_back(h);
          lattice.bond_area.push_back(area);
          lattice.bond_facet_center.push_back(facet);
          lattice.bond_facet_second_moment.push_back(second_moment);
          lattice.bond_facet_inertia.push_back(smaller);
        }
      }
  const std::size_t nodes = lattice.node_position.size();
  lattice.node_phase.assign(nodes, NodePhase::matrix);
  lattice.node_particle.assign(nodes, -1);
  lattice.bond_kind.assign(lattice.bond_nodes.size(), BondKind::matrix);
  lattice.bond_is_contact.assign(lattice.bond_nodes.size(), false);
  for (std::size_t f = 0; f < 6; ++f) lattice.boundary_nodes[names[f]] = std::move(faces[f]);
  lattice.boundary_nodes["corner"] = {0};  // the bottom node of smallest x
  return lattice;
}

}  // namespace forcechain::mesh::test_util
