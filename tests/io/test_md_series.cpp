// The MD output series (io/md_series): per output step md/particles_NNNNN.vtp and
// md/contacts_NNNNN.vtp, read back with VTK's own XML readers, and md.pvd listing every step
// with its time, parsed with VTK's XML parser.
#include "io/md_series.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "dem/md_integrator.h"
#include "test_util.h"
#include "vtk_test_util.h"

namespace forcechain::io {
namespace {

using MdSeriesTest = testing::ScratchDir;

using testing::array;
using testing::read_vtp;

/// A stack of `n` disks (spheres) on a floor under gravity, each overlapping the one below,
/// with a sideways push and spins: contacts from the first step on.
template <int dim>
std::unique_ptr<dem::MdSystem<dim>> stack(int n) {
  dem::Material material;
  material.normal_stiffness = 1e5;
  dem::MaterialTable table;
  table.add(material);
  table.add_wall(dem::WallMaterial{});
  dem::ParticleState<dim> particles;
  const double r = 0.1;
  for (int k = 0; k < n; ++k) {
    Vec<dim> c = Vec<dim>::Constant(0.5);
    c[1] = r + k * (2 * r - 0.005);
    c[0] += 0.01 * k;
    const double m = dem::particle_mass<dim>(2500, r);
    const int i = particles.add(c, r, m, dem::particle_inertia<dim>(m, r));
    particles.velocity[i][0] = 0.1 * (k % 2 ? 1 : -1);
    particles.angular_velocity[i].setConstant(0.5 * k);
  }
  Box<dim> box;
  box.max = Vec<dim>::Ones();
  dem::MdParameters<dim> parameters;
  parameters.gravity[1] = -9.81;
  Vec<dim> up = Vec<dim>::Zero();
  up[1] = 1;
  return std::make_unique<dem::MdSystem<dim>>(
      particles, box,
      std::vector<dem::PlaneWall<dim>>{dem::make_wall<dim>("floor", Vec<dim>::Zero(), up)}, table,
      parameters);
}

struct PvdDataSet {
  double time;
  int part;
  std::string file;
};

std::vector<PvdDataSet> read_pvd(const std::string& path) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  EXPECT_EQ(parser->Parse(), 1) << path;
  vtkXMLDataElement* root = parser->GetRootElement();
  std::vector<PvdDataSet> sets;
  if (!root) return sets;
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (!collection) {
    ADD_FAILURE() << "no Collection in " << path;
    return sets;
  }
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    EXPECT_STREQ(e->GetName(), "DataSet");
    sets.push_back({std::stod(e->GetAttribute("timestep")), std::stoi(e->GetAttribute("part")),
                    e->GetAttribute("file")});
  }
  return sets;
}

template <int dim>
void writes_three_steps(const std::string& directory) {
  auto md = stack<dim>(4);
  const std::size_t n = md->particles().size();
  MdSeriesWriter<dim> series(directory);
  std::vector<double> times;
  std::vector<std::vector<double>> pressures;
  std::vector<ContactNetwork<dim>> networks;
  std::vector<dem::ParticleState<dim>> states;
  for (int step = 0; step < 3; ++step) {
    if (step > 0) md->run(40);
    std::vector<double> pressure(n);
    for (std::size_t i = 0; i < n; ++i) pressure[i] = 1000.0 * (step + 1) + static_cast<double>(i);
    series.write(*md, {{"pressure", pressure}});
    times.push_back(md->time());
    pressures.push_back(pressure);
    networks.push_back(md->contact_network());
    states.push_back(md->particles());
  }
  EXPECT_EQ(series.steps_written(), 3u);
  EXPECT_GT(times[2], times[1]);
  EXPECT_GT(times[1], times[0]);

  for (std::size_t step = 0; step < 3; ++step) {
    const std::string particles_path = series.particles_path(step);
    ASSERT_TRUE(std::filesystem::exists(particles_path)) << particles_path;
    EXPECT_FALSE(std::filesystem::exists(partial_path(particles_path)));
    auto poly = read_vtp(particles_path);
    ASSERT_EQ(static_cast<std::size_t>(poly->GetNumberOfPoints()), n);
    EXPECT_EQ(static_cast<std::size_t>(poly->GetNumberOfVerts()), n);
    auto* pd = poly->GetPointData();
    const auto& s = states[step];
    EXPECT_EQ(array(pd, "radius")->GetNumberOfComponents(), 1);
    EXPECT_EQ(array(pd, "velocity")->GetNumberOfComponents(), 3);
    EXPECT_EQ(array(pd, "force")->GetNumberOfComponents(), 3);
    EXPECT_EQ(array(pd, "angular_velocity")->GetNumberOfComponents(), dim == 2 ? 1 : 3);
    EXPECT_EQ(array(pd, "material")->GetNumberOfComponents(), 1);
    EXPECT_EQ(array(pd, "pressure")->GetNumberOfComponents(), 1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto id = static_cast<vtkIdType>(i);
      double x[3];
      poly->GetPoint(id, x);
      EXPECT_EQ(x[1], s.position[i][1]);
      EXPECT_EQ(array(pd, "radius")->GetComponent(id, 0), s.radius[i]);
      EXPECT_EQ(array(pd, "velocity")->GetComponent(id, 0), s.velocity[i][0]);
      EXPECT_EQ(array(pd, "force")->GetComponent(id, 1), s.force[i][1]);
      EXPECT_EQ(array(pd, "angular_velocity")->GetComponent(id, 0), s.angular_velocity[i][0]);
      EXPECT_EQ(array(pd, "material")->GetComponent(id, 0), s.material[i]);
      EXPECT_EQ(array(pd, "pressure")->GetComponent(id, 0), pressures[step][i]);
    }

    const std::string contacts_path = series.contacts_path(step);
    ASSERT_TRUE(std::filesystem::exists(contacts_path)) << contacts_path;
    auto lines = read_vtp(contacts_path);
    const auto& network = networks[step];
    ASSERT_GT(network.size(), 0u);
    ASSERT_EQ(static_cast<std::size_t>(lines->GetNumberOfCells()), network.size());
    EXPECT_EQ(static_cast<std::size_t>(lines->GetNumberOfPoints()), 2 * network.size());
    auto* cd = lines->GetCellData();
    EXPECT_EQ(array(cd, "tangential_force")->GetNumberOfComponents(), 3);
    for (std::size_t c = 0; c < network.size(); ++c) {
      const auto id = static_cast<vtkIdType>(c);
      EXPECT_EQ(array(cd, "normal_force")->GetComponent(id, 0), network.normal_force[c]);
      EXPECT_EQ(array(cd, "tangential_force")->GetComponent(id, 0), network.tangential_force[c][0]);
      EXPECT_EQ(array(cd, "kind")->GetComponent(id, 0), static_cast<int>(network.kind[c]));
    }
  }

  // md.pvd: both files of each of the 3 steps, at the times they were written, relative to
  // the run directory.
  const auto sets = read_pvd(series.pvd_path());
  ASSERT_EQ(sets.size(), 6u);
  for (std::size_t step = 0; step < 3; ++step) {
    const auto& particles = sets[2 * step];
    const auto& contacts = sets[2 * step + 1];
    EXPECT_EQ(particles.time, times[step]);
    EXPECT_EQ(contacts.time, times[step]);
    EXPECT_EQ(particles.part, 0);
    EXPECT_EQ(contacts.part, 1);
    EXPECT_EQ(directory + "/" + particles.file, series.particles_path(step));
    EXPECT_EQ(directory + "/" + contacts.file, series.contacts_path(step));
  }
  EXPECT_EQ(sets[0].file, "md/particles_00000.vtp");
  EXPECT_EQ(sets[5].file, "md/contacts_00002.vtp");
  EXPECT_FALSE(std::filesystem::exists(partial_path(series.pvd_path())));
}

TEST_F(MdSeriesTest, ThreeSteps2d) { writes_three_steps<2>(file("run2")); }
TEST_F(MdSeriesTest, ThreeSteps3d) { writes_three_steps<3>(file("run3/nested")); }

TEST_F(MdSeriesTest, BadArraysAreRefusedAndTheSeriesStaysAsItWas) {
  auto md = stack<2>(3);
  MdSeriesWriter<2> series(file("run"));
  series.write(*md);
  EXPECT_THROW(series.write(*md, {{"pressure", {1.0}}}), std::invalid_argument);
  EXPECT_THROW(series.write(*md, {{"velocity", std::vector<double>(3, 0.0)}}),
               std::invalid_argument);
  EXPECT_EQ(series.steps_written(), 1u);
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 2u);
  series.write(*md);
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 4u);
  EXPECT_TRUE(exists(series.particles_path(1)));
}

TEST_F(MdSeriesTest, FinalStateFiles) {
  auto md = stack<3>(2);
  write_md_particles_vtp<3>(file("particles.vtp"), md->particles(), md->box());
  write_md_contacts_vtp<3>(file("contacts.vtp"), md->particles(), md->box(), md->contact_network());
  EXPECT_EQ(read_vtp(file("particles.vtp"))->GetNumberOfPoints(), 2);
  EXPECT_EQ(read_vtp(file("contacts.vtp"))->GetNumberOfCells(), 1);
}

TEST_F(MdSeriesTest, UncreatableDirectoryIsAnInputError) {
  write_text("a_file", "not a directory");
  EXPECT_THROW(MdSeriesWriter<2>(file("a_file/run")), InputError);
}

}  // namespace
}  // namespace forcechain::io
