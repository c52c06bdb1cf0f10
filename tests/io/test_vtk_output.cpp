#include "io/vtk_output.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCutter.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "test_util.h"
#include "vtk_test_util.h"

namespace forcechain::io {
namespace {

using VtkOutputTest = testing::ScratchDir;

/// Two unit squares side by side, nodes at their centres, one bond between them.
LatticeGeometry<2> two_cells() {
  LatticeGeometry<2> g;
  g.box.max = Vec<2>(2, 1);
  g.node_position = {Vec<2>(0.5, 0.5), Vec<2>(1.5, 0.5)};
  g.node_phase = {NodePhase::particle, NodePhase::matrix};
  g.node_particle = {4, -1};
  g.node_volume = {1, 1};
  g.node_cell = {{Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(1, 1), Vec<2>(0, 1)},
                 {Vec<2>(1, 0), Vec<2>(2, 0), Vec<2>(2, 1), Vec<2>(1, 1)}};
  g.bond_nodes = {{0, 1}};
  g.bond_kind = {BondKind::interface};
  g.bond_length = {1};
  g.bond_area = {1};
  return g;
}

LatticeSolution<2> two_cells_solution() {
  LatticeSolution<2> s;
  s.displacement = {Vec<2>(0, 0), Vec<2>(-0.01, 0.002)};
  s.rotation = {LatticeSolution<2>::Rot::Constant(0), LatticeSolution<2>::Rot::Constant(0.1)};
  // Node 1 pushes node 0 in −x: compression of 7 N along the bond axis, plus 3 N shear.
  s.bond_force = {Vec<2>(-7, 3)};
  s.bond_moment = {LatticeSolution<2>::Rot::Constant(0)};
  Mat<2> a, b;
  a << -2, 1, 1, -4;
  b << -6, 0, 0, 0;
  s.node_stress = {a, b};
  return s;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

using testing::array;
using testing::read_vtp;

TEST_F(VtkOutputTest, LatticeBondsAndNodes) {
  const std::string path = file("lattice.vtu");
  const auto g = two_cells();
  const auto s = two_cells_solution();
  write_lattice_vtu(path, g, &s);
  EXPECT_FALSE(exists(partial_path(path)));
  const auto grid = read_vtu(path);
  ASSERT_EQ(grid->GetNumberOfPoints(), 2);
  ASSERT_EQ(grid->GetNumberOfCells(), 1);
  EXPECT_EQ(grid->GetCellType(0), VTK_LINE);
  double x[3];
  grid->GetPoint(1, x);
  EXPECT_EQ(x[0], 1.5);
  EXPECT_EQ(x[2], 0.0);  // 2D: z = 0

  auto* cells = grid->GetCellData();
  EXPECT_EQ(array(cells, "bond_kind")->GetTuple1(0), 3);
  EXPECT_EQ(array(cells, "bond_length")->GetTuple1(0), 1);
  auto* force = array(cells, "bond_force");
  ASSERT_EQ(force->GetNumberOfComponents(), 3);
  EXPECT_EQ(force->GetComponent(0, 0), -7);
  EXPECT_EQ(force->GetComponent(0, 1), 3);
  EXPECT_EQ(force->GetComponent(0, 2), 0);
  EXPECT_NEAR(array(cells, "normal_force")->GetTuple1(0), 7, 1e-12);  // compression > 0

  auto* points = grid->GetPointData();
  EXPECT_EQ(array(points, "node_phase")->GetTuple1(1), 2);
  EXPECT_EQ(array(points, "node_particle")->GetTuple1(0), 4);
  auto* u = array(points, "displacement");
  ASSERT_EQ(u->GetNumberOfComponents(), 3);
  EXPECT_EQ(u->GetComponent(1, 0), -0.01);
  auto* sigma = array(points, "node_stress");
  ASSERT_EQ(sigma->GetNumberOfComponents(), 9);
  EXPECT_EQ(sigma->GetComponent(0, 0), -2);  // xx
  EXPECT_EQ(sigma->GetComponent(0, 1), 1);   // xy
  EXPECT_EQ(sigma->GetComponent(0, 4), -4);  // yy
  EXPECT_EQ(sigma->GetComponent(0, 8), 0);   // zz padded
  EXPECT_EQ(grid->GetPointData()->GetTensors(), sigma);

  // Without a solution: geometry only.
  write_lattice_vtu(file("geometry.vtu"), g);
  const auto bare = read_vtu(file("geometry.vtu"));
  EXPECT_EQ(bare->GetNumberOfCells(), 1);
  EXPECT_EQ(bare->GetCellData()->GetAbstractArray("bond_force"), nullptr);
}

TEST_F(VtkOutputTest, CellsAreTheVoronoiPolygonsWithStress) {
  const std::string path = file("cells.vtu");
  const auto g = two_cells();
  const auto s = two_cells_solution();
  write_cells_vtu(path, g, &s);
  const auto grid = read_vtu(path);
  ASSERT_EQ(grid->GetNumberOfCells(), 2);
  EXPECT_EQ(grid->GetNumberOfPoints(), 8);
  EXPECT_EQ(grid->GetCellType(1), VTK_POLYGON);
  EXPECT_EQ(grid->GetCell(1)->GetNumberOfPoints(), 4);
  // The polygon's area is the cell's (shoelace on the points read back).
  double area = 0;
  vtkCell* cell = grid->GetCell(1);
  for (int k = 0; k < 4; ++k) {
    double p[3], q[3];
    grid->GetPoint(cell->GetPointId(k), p);
    grid->GetPoint(cell->GetPointId((k + 1) % 4), q);
    area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
  }
  EXPECT_NEAR(area, 1.0, 1e-14);
  auto* data = grid->GetCellData();
  EXPECT_EQ(array(data, "node_index")->GetTuple1(1), 1);
  EXPECT_EQ(array(data, "node_phase")->GetTuple1(0), 1);
  EXPECT_EQ(array(data, "node_particle")->GetTuple1(0), 4);
  EXPECT_EQ(array(data, "node_stress")->GetNumberOfComponents(), 9);
  EXPECT_EQ(array(data, "stress_yy")->GetTuple1(0), -4);
  EXPECT_EQ(array(data, "pressure")->GetTuple1(0), 3);  // −(−2 − 4)/2
  EXPECT_EQ(array(data, "pressure")->GetTuple1(1), 3);  // −(−6 + 0)/2
}

TEST_F(VtkOutputTest, CellsCarryExtraNodeScalarsInNodeOrder) {
  const auto g = two_cells();
  const auto s = two_cells_solution();
  write_cells_vtu(file("cells-extra.vtu"), g, &s, {{"fem_stress_yy", {-3.5, 2.25}}});
  const auto grid = read_vtu(file("cells-extra.vtu"));
  auto* data = grid->GetCellData();
  EXPECT_EQ(array(data, "fem_stress_yy")->GetTuple1(0), -3.5);
  EXPECT_EQ(array(data, "fem_stress_yy")->GetTuple1(1), 2.25);
  // One value per node, or no file.
  EXPECT_THROW(write_cells_vtu(file("cells-bad.vtu"), g, &s, {{"fem_stress_yy", {1.0}}}),
               std::invalid_argument);
}

/// Two unit cubes side by side along x (box [0, 2] × [0, 1] × [0, 1]), nodes at their centres,
/// each cell a VTK face stream over the 12 shared corners v(x, y, z) = 4x + 2y + z, faces
/// counter-clockwise seen from outside.
LatticeGeometry<3> two_cubes() {
  LatticeGeometry<3> g;
  g.box.max = Vec<3>(2, 1, 1);
  g.node_position = {Vec<3>(0.5, 0.5, 0.5), Vec<3>(1.5, 0.5, 0.5)};
  g.node_phase = {NodePhase::particle, NodePhase::matrix};
  g.node_particle = {3, -1};
  g.node_volume = {1, 1};
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) g.cell_vertices.emplace_back(x, y, z);
  auto v = [](int x, int y, int z) { return 4 * x + 2 * y + z; };
  for (int x0 = 0; x0 < 2; ++x0) {
    const int x1 = x0 + 1;
    g.node_cell_faces.push_back({6,                                                      //
                                 4, v(x0, 0, 0), v(x0, 0, 1), v(x0, 1, 1), v(x0, 1, 0),  // −x
                                 4, v(x1, 0, 0), v(x1, 1, 0), v(x1, 1, 1), v(x1, 0, 1),  // +x
                                 4, v(x0, 0, 0), v(x1, 0, 0), v(x1, 0, 1), v(x0, 0, 1),  // −y
                                 4, v(x0, 1, 0), v(x0, 1, 1), v(x1, 1, 1), v(x1, 1, 0),  // +y
                                 4, v(x0, 0, 0), v(x0, 1, 0), v(x1, 1, 0), v(x1, 0, 0),  // −z
                                 4, v(x0, 0, 1), v(x1, 0, 1), v(x1, 1, 1), v(x0, 1, 1)});
  }
  g.bond_nodes = {{0, 1}};
  g.bond_kind = {BondKind::interface};
  g.bond_length = {1};
  g.bond_area = {1};
  return g;
}

TEST_F(VtkOutputTest, CellsIn3DArePolyhedraThatASliceCuts) {
  // ParaView's Slice is vtkCutter: a plane z = 0.3 through the two cubes must give two unit
  // squares carrying their node's stress. That needs each cell's face stream closed (without
  // one of its faces a cube cuts to nothing); the faces' orientation is the builder's to test.
  const auto g = two_cubes();
  LatticeSolution<3> s;
  s.displacement.assign(2, Vec<3>::Zero());
  s.rotation.assign(2, Vec<3>::Zero());
  Mat<3> a, b;
  a << -1, 0.5, 0.25, 0.5, -2, 0.125, 0.25, 0.125, -3;
  b = 2 * a;
  s.node_stress = {a, b};
  write_cells_vtu(file("cells3.vtu"), g, &s);
  const auto grid = read_vtu(file("cells3.vtu"));
  ASSERT_EQ(grid->GetNumberOfCells(), 2);
  EXPECT_EQ(grid->GetNumberOfPoints(), 12);  // the shared corners, once each
  EXPECT_EQ(grid->GetCellType(0), VTK_POLYHEDRON);
  EXPECT_EQ(grid->GetCell(1)->GetNumberOfFaces(), 6);
  EXPECT_EQ(grid->GetCell(1)->GetNumberOfPoints(), 8);
  auto* data = grid->GetCellData();
  EXPECT_EQ(array(data, "stress_zz")->GetTuple1(0), -3);
  EXPECT_EQ(array(data, "stress_yz")->GetTuple1(1), 0.25);
  EXPECT_EQ(array(data, "stress_xz")->GetTuple1(0), 0.25);
  EXPECT_EQ(array(data, "pressure")->GetTuple1(1), 4);  // −(−2 − 4 − 6)/3

  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0, 0, 0.3);
  plane->SetNormal(0, 0, 1);
  vtkNew<vtkCutter> slice;
  slice->SetCutFunction(plane);
  slice->SetInputData(grid);
  slice->Update();
  vtkPolyData* cut = slice->GetOutput();
  ASSERT_EQ(cut->GetNumberOfCells(), 2);
  double area = 0;
  for (vtkIdType c = 0; c < 2; ++c) {
    vtkCell* polygon = cut->GetCell(c);
    const vtkIdType n = polygon->GetNumberOfPoints();
    double cell_area = 0, centre_x = 0;
    for (vtkIdType k = 0; k < n; ++k) {
      double p[3], q[3];
      cut->GetPoint(polygon->GetPointId(k), p);
      cut->GetPoint(polygon->GetPointId((k + 1) % n), q);
      EXPECT_NEAR(p[2], 0.3, 1e-14);
      cell_area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
      centre_x += p[0] / double(n);
    }
    area += std::abs(cell_area);
    // The cut polygon left of x = 1 carries node 0's stress, the right one node 1's.
    const double zz = array(cut->GetCellData(), "stress_zz")->GetTuple1(c);
    EXPECT_EQ(zz, centre_x < 1 ? -3 : -6) << "cut polygon " << c << " at x " << centre_x;
  }
  EXPECT_NEAR(area, 2.0, 1e-12);
}

TEST_F(VtkOutputTest, CellsOfALatticeWithoutThemAreVertices) {
  LatticeGeometry<3> g;
  g.node_position = {Vec<3>(0.1, 0.2, 0.3), Vec<3>(0.4, 0.5, 0.6)};
  g.node_phase = {NodePhase::matrix, NodePhase::void_space};
  g.node_particle = {-1, -1};
  write_cells_vtu(file("cells3.vtu"), g);
  const auto grid = read_vtu(file("cells3.vtu"));
  ASSERT_EQ(grid->GetNumberOfCells(), 2);
  EXPECT_EQ(grid->GetCellType(0), VTK_VERTEX);
  double x[3];
  grid->GetPoint(1, x);
  EXPECT_EQ(x[2], 0.6);
}

TEST_F(VtkOutputTest, ParticlesWithRadiusAndArrays) {
  const std::string path = file("particles.vtp");
  Packing<3> p;
  p.box.max = Vec<3>(3, 3, 3);
  p.add(Vec<3>(1, 1, 1), 0.5);
  p.add(Vec<3>(2, 2, 2), 0.25);
  p.add(Vec<3>(2, 1, 1), 0.125);
  write_particles_vtp<3>(path, p, {{"pressure", {10, 20, 30}}},
                         {{"velocity", {Vec<3>(1, 0, 0), Vec<3>(0, 1, 0), Vec<3>(0, 0, 1)}}});
  const auto poly = read_vtp(path);
  ASSERT_EQ(poly->GetNumberOfPoints(), 3);
  EXPECT_EQ(poly->GetNumberOfVerts(), 3);
  double x[3];
  poly->GetPoint(2, x);
  EXPECT_EQ(x[0], 2);
  EXPECT_EQ(array(poly->GetPointData(), "radius")->GetTuple1(1), 0.25);
  EXPECT_EQ(array(poly->GetPointData(), "pressure")->GetTuple1(2), 30);
  EXPECT_EQ(array(poly->GetPointData(), "velocity")->GetComponent(2, 2), 1);

  EXPECT_THROW(write_particles_vtp<3>(file("bad.vtp"), p, {{"pressure", {1}}}),
               std::invalid_argument);
  EXPECT_FALSE(exists(file("bad.vtp")));
}

TEST_F(VtkOutputTest, ContactsAsBranchSegments) {
  const std::string path = file("contacts.vtp");
  Packing<2> p;
  p.box.max = Vec<2>(4, 2);
  p.add(Vec<2>(1, 1), 1);
  p.add(Vec<2>(3, 1), 1);
  ContactNetwork<2> c;
  c.add(0, 1, Vec<2>(2, 1), Vec<2>(1, 0), Vec<2>(2, 0), Vec<2>(-5, 1),
        ContactKind::cementing_bridge);
  write_contacts_vtp(path, p, c);
  const auto poly = read_vtp(path);
  ASSERT_EQ(poly->GetNumberOfLines(), 1);
  ASSERT_EQ(poly->GetNumberOfPoints(), 2);
  double a[3], b[3];
  poly->GetPoint(0, a);
  poly->GetPoint(1, b);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(b[0], 3);
  EXPECT_EQ(b[2], 0);
  auto* data = poly->GetCellData();
  EXPECT_EQ(array(data, "normal_force")->GetTuple1(0), 5);
  EXPECT_EQ(array(data, "tangential_force")->GetNumberOfComponents(), 3);
  EXPECT_EQ(array(data, "tangential_force")->GetComponent(0, 1), 1);
  EXPECT_EQ(array(data, "kind")->GetTuple1(0), 3);
  EXPECT_EQ(array(data, "particle_j")->GetTuple1(0), 1);
}

TEST_F(VtkOutputTest, PvdListsTheFiles) {
  const std::string path = file("series.pvd");
  write_pvd(path,
            {{0.0, "step0/lattice.vtu"}, {0.5, "step1/lattice.vtu"}, {0.5, "step1/cells.vtu", 1}});
  EXPECT_FALSE(exists(partial_path(path)));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  EXPECT_NE(s.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(s.find("timestep=\"0.5\" group=\"\" part=\"1\" file=\"step1/cells.vtu\""),
            std::string::npos)
      << s;
}

TEST_F(VtkOutputTest, AFailedWriteLeavesNoFile) {
  const auto g = two_cells();
  const std::string path = file("no/such/dir/lattice.vtu");
  EXPECT_THROW(write_lattice_vtu(path, g), InputError);
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));
  EXPECT_THROW(write_pvd(file("no/such/dir/a.pvd"), {}), InputError);
  // Inconsistent input is refused before anything is written.
  auto s = two_cells_solution();
  s.node_stress.pop_back();
  EXPECT_THROW(write_cells_vtu(file("cells.vtu"), g, &s), std::invalid_argument);
  EXPECT_FALSE(exists(file("cells.vtu")));
  EXPECT_FALSE(exists(partial_path(file("cells.vtu"))));
}

}  // namespace
}  // namespace forcechain::io
