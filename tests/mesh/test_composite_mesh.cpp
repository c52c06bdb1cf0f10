// The composite mesh of particles and bridges (mesh/composite_mesh.h) against closed-form
// areas: the polygons hold the disks' areas, a bridge's matrix is the strip between the
// centres minus the two disks.
#include "mesh/composite_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/errors.h"

namespace forcechain::mesh {
namespace {

// Two disks of radius R at centres (±L/2, 0) in a box around them, joined by one bridge of
// half-width w R.
struct TwoDisks {
  double R = 1, L = 2.4, w = 0.5;
  Packing<2> packing;
  Box<2> box;
  TwoDisks() {
    box.min = Vec<2>(-3, -2);
    box.max = Vec<2>(3, 2);
    packing.box = box;
    packing.add(Vec<2>(-0.5 * L, 0), R);
    packing.add(Vec<2>(0.5 * L, 0), R);
  }
  // Strip |t| ≤ h between the centres minus, per disk, ∫_{−h}^{h} √(R² − t²) dt.
  double exact_matrix_area() const {
    const double h = w * R;
    return 2 * h * L - 2 * (h * std::sqrt(R * R - h * h) + R * R * std::asin(h / R));
  }
  SimplexMesh<2> mesh(double cell_size, CompositeMeshReport& report) const {
    CompositeMeshParameters p;
    p.cell_size = cell_size;
    return build_composite_mesh(packing, box, {{0, 1}}, w, Vec<2>(-0.5 * L, 0), p, &report);
  }
};

TEST(CompositeMesh, ParticlesHoldTheDisksAreasAndTheBridgeItsStrip) {
  const TwoDisks s;
  for (double cell_size : {0.2, 0.1, 0.05}) {
    CompositeMeshReport r;
    const auto mesh = s.mesh(cell_size, r);
    // Constrained outlines of equal area: exact to rounding.
    EXPECT_NEAR(r.particle_volume_error, 0, 1e-12) << "cell size " << cell_size;
    EXPECT_NEAR(mesh.phase_volume(NodePhase::particle), 2 * M_PI, 1e-11);
    // The matrix: the polygon's chords against the arcs inside the strip, at most the
    // sagitta h²/(8R) along the strip's 2 × 2wR of outline (0.6 h² of the area here; the
    // polygons of equal area cut and add about as much, so it is far less).
    const double matrix_error = std::abs(r.matrix_volume / s.exact_matrix_area() - 1);
    EXPECT_LT(matrix_error, 0.6 * cell_size * cell_size) << "cell size " << cell_size;
    std::printf("cell size %.3f: %zu cells, matrix area error %.2e, smallest angle %.1f°\n",
                cell_size, r.cells, matrix_error, r.min_angle * 180 / M_PI);
    EXPECT_NEAR(r.matrix_volume_fraction, r.matrix_volume / 24.0, 1e-15);
    EXPECT_EQ(r.removed_cells, 0u);
    EXPECT_EQ(r.cells, r.particle_cells + r.matrix_cells);
    // Delaunay refinement's angle bound (B = 0.125 ↔ 20.7°) where no input angle is smaller.
    EXPECT_GT(r.min_angle * 180 / M_PI, 20.0);
    // Every cell within the size bound, each labelled by where it lies.
    for (std::size_t c = 0; c < mesh.cells(); ++c) {
      Vec<2> centroid = Vec<2>::Zero();
      for (int k = 0; k < 3; ++k) centroid += mesh.vertex[std::size_t(mesh.cell[c][k])] / 3.0;
      for (int k = 0; k < 3; ++k)
        ASSERT_LE((mesh.vertex[std::size_t(mesh.cell[c][k])] -
                   mesh.vertex[std::size_t(mesh.cell[c][(k + 1) % 3])])
                      .norm(),
                  cell_size * (1 + 1e-9));
      const double area = mesh.cell_volume(c);
      ASSERT_GT(area, 0);
      if (mesh.cell_phase[c] == NodePhase::particle) {
        const int i = mesh.cell_particle[c];
        ASSERT_TRUE(i == 0 || i == 1);
        ASSERT_LT((centroid - s.packing.center[std::size_t(i)]).norm(), s.R * 1.01);
      } else {
        ASSERT_EQ(mesh.cell_phase[c], NodePhase::matrix);
        ASSERT_EQ(mesh.cell_bridge[c], 0);
        ASSERT_LE(std::abs(centroid[1]), s.w * s.R + 1e-12);
        ASSERT_GT((centroid - s.packing.center[0]).norm(), s.R * 0.99);
        ASSERT_GT((centroid - s.packing.center[1]).norm(), s.R * 0.99);
      }
    }
  }
}

TEST(CompositeMesh, FloatingParticleIsRemovedAndTheBoxClipsTheOutlines) {
  TwoDisks s;
  s.packing.add(Vec<2>(0, 1.5), 0.4);  // no bridge: floats
  s.packing.add(Vec<2>(-3, -2), 0.5);  // a quarter in the box's corner, also floating
  CompositeMeshReport r;
  const auto mesh = s.mesh(0.1, r);
  EXPECT_NEAR(r.removed_volume, M_PI * (0.16 + 0.25 / 4), 1e-11);
  EXPECT_NEAR(r.particle_volume, 2 * M_PI, 1e-11);
  // The corner's 32-gon has vertices on the axes: the box clips exactly a quarter of its area.
  EXPECT_NEAR(r.particle_volume_error, 0, 1e-12);
  for (const auto& x : mesh.vertex) EXPECT_TRUE(s.box.contains(x, 1e-12));
}

TEST(CompositeMesh, PointsOutsideTheCellsMoveOntoTheNearestCell) {
  const TwoDisks s;
  CompositeMeshReport r;
  const auto mesh = s.mesh(0.1, r);
  // In a particle; in the pore above the bridge (nearest: the bridge's side at y = w R); on
  // the disk's circle between two polygon vertices (just outside the polygon).
  const double angle = M_PI / 40;  // mid-edge of the 63-gon is near; any off-vertex angle
  const std::vector<Vec<2>> points = {
      Vec<2>(-1.2, 0.3), Vec<2>(0, 0.9),
      s.packing.center[0] + s.R * Vec<2>(std::cos(M_PI + angle), std::sin(M_PI + angle))};
  std::vector<int> cell;
  const auto moved = points_in_mesh(mesh, points, &cell);
  EXPECT_NEAR((moved[0] - points[0]).norm(), 0, 1e-15);
  EXPECT_EQ(mesh.cell_phase[std::size_t(cell[0])], NodePhase::particle);
  EXPECT_NEAR(moved[1][0], 0, 1e-9);
  EXPECT_NEAR(moved[1][1], s.w * s.R, 1e-6);
  EXPECT_EQ(mesh.cell_phase[std::size_t(cell[1])], NodePhase::matrix);
  EXPECT_LT((moved[2] - points[2]).norm(), 0.01);  // the sagitta of a chord ≤ 0.1
  EXPECT_EQ(mesh.cell_particle[std::size_t(cell[2])], 0);
}

TEST(CompositeMesh, BadCellSizeIsInputError) {
  const TwoDisks s;
  CompositeMeshParameters p;
  p.cell_size = 0;
  EXPECT_THROW(build_composite_mesh(s.packing, s.box, {{0, 1}}, 0.5, Vec<2>::Zero(), p),
               InputError);
  p.cell_size = 0.01;
  p.max_vertices = 1000;
  EXPECT_THROW(build_composite_mesh(s.packing, s.box, {{0, 1}}, 0.5, Vec<2>::Zero(), p),
               NumericalError);
}

}  // namespace
}  // namespace forcechain::mesh
