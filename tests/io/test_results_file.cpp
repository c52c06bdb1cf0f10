#include "io/results_file.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "test_util.h"

namespace forcechain::io {
namespace {

using ResultsFileTest = testing::ScratchDir;

Packing<2> two_disks() {
  Packing<2> p;
  p.box.min = Vec<2>(0, 0);
  p.box.max = Vec<2>(4, 2);
  p.box.periodic = {true, false};
  p.add(Vec<2>(1, 1), 1);
  p.add(Vec<2>(3, 1), 0.75);
  return p;
}

/// A triangle of nodes 0, 1, 2 with bonds 0–1, 1–2, 2–0.
LatticeGeometry<2> triangle() {
  LatticeGeometry<2> g;
  g.box.min = Vec<2>(0, 0);
  g.box.max = Vec<2>(4, 2);
  g.node_position = {Vec<2>(1, 1), Vec<2>(3, 1), Vec<2>(2, 1.5)};
  g.node_phase = {NodePhase::particle, NodePhase::particle, NodePhase::matrix};
  g.node_particle = {0, 1, -1};
  g.node_volume = {1.0, 1.5, 0.5};
  g.bond_nodes = {{0, 1}, {1, 2}, {2, 0}};
  g.bond_kind = {BondKind::interface, BondKind::matrix, BondKind::interface};
  g.bond_length = {2.0, std::sqrt(1.25), std::sqrt(1.25)};
  g.bond_area = {0.1, 0.2, 0.3};
  return g;
}

LatticeSolution<2> triangle_solution() {
  LatticeSolution<2> s;
  for (int a = 0; a < 3; ++a) {
    s.displacement.push_back(Vec<2>(0.01 * a, -0.02 * a));
    s.rotation.push_back(LatticeSolution<2>::Rot::Constant(0.001 * a));
    Mat<2> sigma;
    sigma << -1e6 * (a + 1), 2e5, 2e5, -3e6;
    s.node_stress.push_back(sigma);
  }
  for (int b = 0; b < 3; ++b) {
    s.bond_force.push_back(Vec<2>(10.0 * (b + 1), -5.0));
    s.bond_moment.push_back(LatticeSolution<2>::Rot::Constant(0.5 * b));
  }
  s.iterations = 17;
  s.relative_residual = 3e-9;
  s.converged = true;
  return s;
}

ContactNetwork<2> one_contact(const std::string& method, double force) {
  ContactNetwork<2> c;
  c.method = method;
  c.add(0, 1, Vec<2>(2, 1), Vec<2>(1, 0), Vec<2>(2, 0), Vec<2>(-force, 0.25), ContactKind::contact);
  return c;
}

TEST_F(ResultsFileTest, EveryDatasetOfTheSchemaWithShapesAndUnits) {
  const std::string path = file("results.h5");
  const auto packing = two_disks();
  const auto lattice = triangle();
  const auto solution = triangle_solution();
  const auto lem = one_contact("lem", 4.0), md = one_contact("md", 6.0);
  ResultsView<2> view;
  view.packing = &packing;
  view.lattice = &lattice;
  view.solution = &solution;
  view.contacts = {{"lem", &lem}, {"md", &md}};
  view.write_extra.push_back([](H5File& f) {
    f.write("/analysis/coordination", std::vector<double>{1, 1}, 2, 1, "1");
  });
  write_results(path, view);
  ASSERT_TRUE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));

  const H5File f = H5File::open_read(path);
  struct Expected {
    const char* name;
    std::vector<std::size_t> shape;
    const char* units;
  };
  const std::vector<Expected> schema = {{"/packing/center", {2, 2}, "m"},
                                        {"/packing/radius", {2}, "m"},
                                        {"/lattice/node_position", {3, 2}, "m"},
                                        {"/lattice/node_phase", {3}, "1"},
                                        {"/lattice/node_particle", {3}, "1"},
                                        {"/lattice/node_volume", {3}, "m^2"},
                                        {"/lattice/bond_nodes", {3, 2}, "1"},
                                        {"/lattice/bond_kind", {3}, "1"},
                                        {"/lattice/bond_length", {3}, "m"},
                                        {"/lattice/bond_area", {3}, "m^2"},
                                        {"/lem/displacement", {3, 2}, "m"},
                                        {"/lem/rotation", {3, 1}, "rad"},
                                        {"/lem/bond_force", {3, 2}, "N"},
                                        {"/lem/bond_moment", {3, 1}, "N*m"},
                                        {"/lem/node_stress", {3, 2, 2}, "Pa"},
                                        {"/contacts/lem/pairs", {1, 2}, "1"},
                                        {"/contacts/lem/point", {1, 2}, "m"},
                                        {"/contacts/lem/normal", {1, 2}, "1"},
                                        {"/contacts/lem/branch", {1, 2}, "m"},
                                        {"/contacts/lem/normal_force", {1}, "N"},
                                        {"/contacts/lem/tangential_force", {1, 2}, "N"},
                                        {"/contacts/lem/kind", {1}, "1"},
                                        {"/contacts/md/normal_force", {1}, "N"},
                                        {"/analysis/coordination", {2}, "1"}};
  for (const auto& e : schema) {
    SCOPED_TRACE(e.name);
    ASSERT_TRUE(f.exists(e.name));
    const auto a = f.read<double>(e.name);
    EXPECT_EQ(a.shape, e.shape);
    EXPECT_EQ(a.units, e.units);
  }
  // Values, one or two per group.
  EXPECT_EQ(f.read<double>("/packing/center").values, (std::vector<double>{1, 1, 3, 1}));
  EXPECT_EQ(f.read<double>("/packing/radius").values, (std::vector<double>{1, 0.75}));
  EXPECT_EQ(f.read_double_attribute("/packing", "box_max"), (std::vector<double>{4, 2}));
  EXPECT_EQ(f.read_bool_attribute("/packing", "periodic"), (std::vector<bool>{true, false}));
  EXPECT_EQ(f.read<int>("/lattice/node_phase").values, (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(f.read<int>("/lattice/node_particle").values, (std::vector<int>{0, 1, -1}));
  EXPECT_EQ(f.read<int>("/lattice/bond_nodes").values, (std::vector<int>{0, 1, 1, 2, 2, 0}));
  EXPECT_EQ(f.read<int>("/lattice/bond_kind").values, (std::vector<int>{3, 2, 3}));
  EXPECT_EQ(f.read<double>("/lem/bond_force").values[2], 20.0);
  // node_stress is row-major σ_xx σ_xy σ_yx σ_yy per node.
  const auto sigma = f.read<double>("/lem/node_stress").values;
  EXPECT_EQ(sigma[4 * 1 + 0], -2e6);
  EXPECT_EQ(sigma[4 * 1 + 1], 2e5);
  EXPECT_EQ(sigma[4 * 1 + 3], -3e6);
  EXPECT_EQ(f.read_bool_attribute("/lem", "converged"), std::vector<bool>{true});
  EXPECT_EQ(f.read<double>("/contacts/lem/normal_force").values, std::vector<double>{4.0});
  EXPECT_EQ(f.read<double>("/contacts/md/normal_force").values, std::vector<double>{6.0});
  EXPECT_EQ(f.members("/contacts"), (std::vector<std::string>{"lem", "md"}));

  const auto back = read_contacts_h5<2>(path, "md");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back.pairs[0], (std::array<int, 2>{0, 1}));
  EXPECT_EQ(back.normal_force[0], 6.0);
  EXPECT_EQ(back.tangential_force[0], Vec<2>(0, 0.25));
  EXPECT_EQ(back.kind[0], ContactKind::contact);
}

TEST_F(ResultsFileTest, APackingOnlyFileHasNoOtherGroups) {
  const std::string path = file("packing_only.h5");
  const auto packing = two_disks();
  ResultsView<2> view;
  view.packing = &packing;
  write_results(path, view);
  const H5File f = H5File::open_read(path);
  EXPECT_TRUE(f.exists("/packing"));
  EXPECT_FALSE(f.exists("/lattice"));
  EXPECT_FALSE(f.exists("/lem"));
  EXPECT_FALSE(f.exists("/contacts"));
  EXPECT_EQ(f.members("/"), (std::vector<std::string>{"packing"}));
}

TEST_F(ResultsFileTest, PackingRoundTrip2DAnd3D) {
  const std::string path2 = file("p2.h5"), path3 = file("p3.h5");
  auto p2 = two_disks();
  p2.id = {10, 20};
  ResultsView<2> v2;
  v2.packing = &p2;
  write_results(path2, v2);
  const auto q2 = read_packing_h5<2>(path2);
  ASSERT_EQ(q2.size(), 2u);
  EXPECT_EQ(q2.center[1], p2.center[1]);
  EXPECT_EQ(q2.radius, p2.radius);
  EXPECT_EQ(q2.id, p2.id);
  EXPECT_TRUE(q2.label.empty());
  EXPECT_EQ(q2.box.min, p2.box.min);
  EXPECT_EQ(q2.box.max, p2.box.max);
  EXPECT_EQ(q2.box.periodic, p2.box.periodic);

  Packing<3> p3;
  p3.box.max = Vec<3>(2, 2, 2);
  p3.box.periodic = {false, false, true};
  p3.add(Vec<3>(0.5, 0.5, 0.5), 0.25);
  p3.add(Vec<3>(1.5, 1.5, 1.5), 0.5);
  ResultsView<3> v3;
  v3.packing = &p3;
  write_results(path3, v3);
  const auto q3 = read_packing_h5<3>(path3);
  EXPECT_EQ(q3.center, p3.center);
  EXPECT_EQ(q3.box.periodic, p3.box.periodic);

  // The wrong dimension is a clear input error.
  try {
    read_packing_h5<3>(path2);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3D"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/packing/center"), std::string::npos) << e.what();
  }
}

TEST_F(ResultsFileTest, LatticeRoundTripKeepsWhatTheLemNeeds) {
  // A lattice as the lattice stage leaves it (facets, cells, bridges, the bonds' lengths inside
  // the particles) is read back exactly: a later run's LEM Input solves the same bonds.
  auto g = triangle();
  g.bond_is_contact = {true, false, false};
  g.bond_facet_center = {Vec<2>(2, 1.1), Vec<2>(2.5, 1.3), Vec<2>(1.5, 1.2)};
  g.bond_facet_inertia = {1e-3, 2e-3, 3e-3};
  g.node_cell = {{Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(0, 1)}, {}, {Vec<2>(2, 2), Vec<2>(3, 2)}};
  g.node_bridge = {-1, -1, 0};
  g.bridge_pairs = {{0, 1}};
  g.bond_particle_length = {{1.25, 0.875}, {0.0, 0.0}, {0.0, 0.5}};
  g.boundary_nodes["bottom"] = {0, 1};
  const std::string path = file("lattice.h5");
  {
    H5File out = H5File::create(path);
    write_lattice(out, g, "/lattice");
    out.commit();
  }
  const auto r = read_lattice_h5<2>(path);
  EXPECT_EQ(r.node_position, g.node_position);
  EXPECT_EQ(r.bond_nodes, g.bond_nodes);
  EXPECT_EQ(r.bond_facet_center, g.bond_facet_center);
  EXPECT_EQ(r.bond_particle_length, g.bond_particle_length);
  EXPECT_EQ(r.node_cell[0], g.node_cell[0]);
  EXPECT_EQ(r.boundary_nodes.at("bottom"), g.boundary_nodes.at("bottom"));
}

TEST_F(ResultsFileTest, A3DLatticeRoundTripKeepsItsPolyhedraAndFacetMoments) {
  // A 3D lattice is read back with each node's Voronoi polyhedron (face streams over shared
  // vertices) and each facet's second-moment tensor: what cells.vtu and the 3D elements need.
  LatticeGeometry<3> g;
  g.box.max = Vec<3>(2, 1, 1);
  g.node_position = {Vec<3>(0.5, 0.5, 0.5), Vec<3>(1.5, 0.5, 0.5)};
  g.node_phase = {NodePhase::matrix, NodePhase::matrix};
  g.node_particle = {-1, -1};
  g.node_volume = {1, 1};
  g.bond_nodes = {{0, 1}};
  g.bond_kind = {BondKind::matrix};
  g.bond_is_contact = {false};
  g.bond_length = {1};
  g.bond_area = {1};
  g.bond_facet_center = {Vec<3>(1, 0.5, 0.5)};
  g.bond_facet_inertia = {1.0 / 12};
  Mat<3> moment;
  moment << 0, 0, 0, 0, 1.0 / 12, 0.01, 0, 0.01, 1.0 / 12;
  g.bond_facet_second_moment = {moment};
  g.cell_vertices = {Vec<3>(0, 0, 0), Vec<3>(1, 0, 0), Vec<3>(0, 1, 0), Vec<3>(0, 0, 1)};
  g.node_cell_faces = {{2, 3, 0, 1, 2, 3, 0, 3, 1}, {1, 3, 1, 2, 3}};
  g.boundary_nodes["bottom"] = {0, 1};
  const std::string path = file("lattice3.h5");
  {
    H5File out = H5File::create(path);
    write_lattice(out, g, "/lattice");
    out.commit();
  }
  const auto r = read_lattice_h5<3>(path);
  EXPECT_EQ(r.node_position, g.node_position);
  EXPECT_EQ(r.cell_vertices, g.cell_vertices);
  EXPECT_EQ(r.node_cell_faces, g.node_cell_faces);
  ASSERT_EQ(r.bond_facet_second_moment.size(), 1u);
  EXPECT_EQ(r.bond_facet_second_moment[0], moment);  // row-major round trip, exact
  EXPECT_TRUE(r.node_cell.empty());
}

TEST_F(ResultsFileTest, ReadPackingMissingFileOrDatasetIsAnInputError) {
  try {
    read_packing_h5<2>(file("nothing.h5"));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing.h5"), std::string::npos) << e.what();
  }
  // A results file without a packing group.
  const std::string no_packing = file("no_packing.h5");
  const auto lattice = triangle();
  ResultsView<2> view;
  view.lattice = &lattice;
  write_results(no_packing, view);
  try {
    read_packing_h5<2>(no_packing);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/packing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_packing.h5"), std::string::npos) << e.what();
  }
  // A packing group without its radius dataset.
  const std::string no_radius = file("no_radius.h5");
  {
    H5File f = H5File::create(no_radius);
    f.write("/packing/center", std::vector<double>{1, 1}, 1, 2, "m");
    f.commit();
  }
  try {
    read_packing_h5<2>(no_radius);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/packing/radius"), std::string::npos) << e.what();
  }
}

TEST_F(ResultsFileTest, APackingThatFailsValidationIsAnInputError) {
  const std::string path = file("bad.h5");
  auto p = two_disks();
  p.radius[1] = -1;
  {
    H5File f = H5File::create(path);
    write_packing(f, p);
    f.commit();
  }
  EXPECT_THROW(read_packing_h5<2>(path), InputError);
}

TEST_F(ResultsFileTest, AWriterThatThrowsMidwayLeavesNoFile) {
  const std::string path = file("failed.h5");
  const auto packing = two_disks();
  ResultsView<2> view;
  view.packing = &packing;
  view.write_extra.push_back([](H5File&) { throw NumericalError("stage failed"); });
  EXPECT_THROW(write_results(path, view), NumericalError);
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));

  const std::string elsewhere = file("missing_dir/results.h5");
  EXPECT_THROW(write_results(elsewhere, view), InputError);
  EXPECT_FALSE(exists(elsewhere));
}

TEST_F(ResultsFileTest, ASolutionOfAnotherLatticeIsRejectedBeforeWriting) {
  const std::string path = file("mismatch.h5");
  const auto lattice = triangle();
  auto solution = triangle_solution();
  solution.bond_force.pop_back();
  ResultsView<2> view;
  view.lattice = &lattice;
  view.solution = &solution;
  EXPECT_THROW(write_results(path, view), std::invalid_argument);
  EXPECT_FALSE(exists(path));
  EXPECT_FALSE(exists(partial_path(path)));
}

}  // namespace
}  // namespace forcechain::io
