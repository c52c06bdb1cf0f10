#include "io/vtk_output.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace forcechain::io {

namespace {

// The process's VTK compression (set_vtk_compression): set from the scene before any stage
// runs, read by writers that may run on several threads at once. The default is the scene's.
std::atomic<int> vtk_compressor{int(VtkCompression::lz4)};
std::atomic<int> vtk_compression_level{5};

template <int dim>
void set_point(vtkPoints* points, vtkIdType i, const Vec<dim>& x) {
  points->SetPoint(i, x[0], x[1], dim == 3 ? x[dim - 1] : 0.0);
}

template <int dim>
vtkSmartPointer<vtkPoints> make_points(const std::vector<Vec<dim>>& positions) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) set_point<dim>(points, i, positions[i]);
  return points;
}

vtkSmartPointer<vtkDoubleArray> double_array(const std::string& name, int components,
                                             std::size_t tuples) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name.c_str());
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  return a;
}

vtkSmartPointer<vtkIntArray> int_array(const std::string& name, const std::vector<int>& values) {
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name.c_str());
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
  return a;
}

vtkSmartPointer<vtkDoubleArray> scalar_array(const std::string& name,
                                             const std::vector<double>& values) {
  auto a = double_array(name, 1, values.size());
  for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
  return a;
}

template <class Vector>
vtkSmartPointer<vtkDoubleArray> vector_array(const std::string& name,
                                             const std::vector<Vector>& values) {
  constexpr int n = Vector::SizeAtCompileTime;
  const int components = n == 1 ? 1 : 3;
  auto a = double_array(name, components, values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    double v[3] = {0, 0, 0};
    for (int k = 0; k < n; ++k) v[k] = values[i][k];
    a->SetTuple(static_cast<vtkIdType>(i), v);
  }
  return a;
}

template <int dim>
std::array<double, 9> padded_tensor(const Mat<dim>& t) {
  std::array<double, 9> v{};
  for (int r = 0; r < dim; ++r)
    for (int c = 0; c < dim; ++c) v[3 * r + c] = t(r, c);
  return v;
}

template <int dim>
vtkSmartPointer<vtkDoubleArray> tensor_array(const std::string& name,
                                             const std::vector<Mat<dim>>& values) {
  auto a = double_array(name, 9, values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    a->SetTuple(static_cast<vtkIdType>(i), padded_tensor<dim>(values[i]).data());
  return a;
}

template <class Enum>
std::vector<int> codes(const std::vector<Enum>& values) {
  std::vector<int> out;
  out.reserve(values.size());
  for (auto v : values) out.push_back(static_cast<int>(v));
  return out;
}

void require_size(const std::string& path, const std::string& what, std::size_t found,
                  std::size_t expected) {
  if (found != expected)
    throw std::invalid_argument(path + ": " + what + " has " + std::to_string(found) +
                                " entries, expected " + std::to_string(expected));
}

/// Writes `data` with a VTK XML writer to partial_path(path), then renames it. VTK reports a
/// failed open only through its output window, so the partial file is opened once here first
/// to throw a clear error.
template <class Writer>
void write_atomically(const std::string& path, vtkDataObject* data) {
  const std::string partial = partial_path(path);
  {
    std::ofstream probe(partial, std::ios::binary);
    require_input(static_cast<bool>(probe),
                  "cannot create the VTK file " + partial + ": expected a writable directory");
  }
  vtkNew<Writer> writer;
  writer->SetFileName(partial.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary: ParaView reads it, a third smaller than base64
  switch (VtkCompression(vtk_compressor.load())) {
    case VtkCompression::none:
      writer->SetCompressorTypeToNone();
      break;
    case VtkCompression::lz4:
      writer->SetCompressorTypeToLZ4();
      break;
    case VtkCompression::zlib:
      writer->SetCompressorTypeToZLib();
      break;
  }
  if (writer->GetCompressor()) writer->SetCompressionLevel(vtk_compression_level.load());
  writer->SetHeaderTypeToUInt64();  // arrays over 4 GB
  if (writer->Write() != 1 || writer->GetErrorCode() != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("writing the VTK file " + partial + " failed");
  }
  commit_file(path);
}

}  // namespace

void set_vtk_compression(VtkCompression compression, int level) {
  if (level < 1 || level > 9)
    throw std::invalid_argument("set_vtk_compression: level " + std::to_string(level) +
                                " outside 1…9");
  vtk_compressor = int(compression);
  vtk_compression_level = level;
}

template <int dim>
void write_lattice_vtu(const std::string& path, const LatticeGeometry<dim>& lattice,
                       const LatticeSolution<dim>* solution) {
  const std::size_t m = lattice.nodes(), b = lattice.bonds();
  require_size(path, "node_phase", lattice.node_phase.size(), m);
  require_size(path, "node_particle", lattice.node_particle.size(), m);
  require_size(path, "bond_kind", lattice.bond_kind.size(), b);
  require_size(path, "bond_length", lattice.bond_length.size(), b);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(make_points<dim>(lattice.node_position));
  grid->Allocate(static_cast<vtkIdType>(b));
  for (const auto& bond : lattice.bond_nodes) {
    const vtkIdType ids[2] = {bond[0], bond[1]};
    grid->InsertNextCell(VTK_LINE, 2, ids);
  }
  grid->GetCellData()->AddArray(int_array("bond_kind", codes(lattice.bond_kind)));
  grid->GetCellData()->AddArray(scalar_array("bond_length", lattice.bond_length));
  grid->GetPointData()->AddArray(int_array("node_phase", codes(lattice.node_phase)));
  grid->GetPointData()->AddArray(int_array("node_particle", lattice.node_particle));
  if (solution) {
    require_size(path, "bond_force", solution->bond_force.size(), b);
    require_size(path, "displacement", solution->displacement.size(), m);
    require_size(path, "rotation", solution->rotation.size(), m);
    require_size(path, "node_stress", solution->node_stress.size(), m);
    std::vector<double> normal_force(b);
    for (std::size_t k = 0; k < b; ++k) {
      const Vec<dim> axis = lattice.node_position[lattice.bond_nodes[k][1]] -
                            lattice.node_position[lattice.bond_nodes[k][0]];
      // Force of b on a along −e_ab pushes a away from b: compression, positive.
      normal_force[k] = -solution->bond_force[k].dot(axis) / axis.norm();
    }
    grid->GetCellData()->AddArray(vector_array("bond_force", solution->bond_force));
    grid->GetCellData()->AddArray(scalar_array("normal_force", normal_force));
    grid->GetPointData()->AddArray(vector_array("displacement", solution->displacement));
    grid->GetPointData()->AddArray(vector_array("rotation", solution->rotation));
    grid->GetPointData()->SetTensors(tensor_array<dim>("node_stress", solution->node_stress));
  }
  write_atomically<vtkXMLUnstructuredGridWriter>(path, grid);
}

template <int dim>
void write_cells_vtu(const std::string& path, const LatticeGeometry<dim>& lattice,
                     const LatticeSolution<dim>* solution,
                     const std::map<std::string, std::vector<double>>& node_scalars) {
  const std::size_t m = lattice.nodes();
  for (const auto& [name, values] : node_scalars) require_size(path, name, values.size(), m);
  require_size(path, "node_phase", lattice.node_phase.size(), m);
  require_size(path, "node_particle", lattice.node_particle.size(), m);
  if (solution) require_size(path, "node_stress", solution->node_stress.size(), m);
  const bool polygons = dim == 2 && lattice.node_cell.size() == m;
  const bool polyhedra = dim == 3 && lattice.node_cell_faces.size() == m;

  vtkSmartPointer<vtkPoints> points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  // 3D: the cells' shared vertices are the points; each cell's face stream indexes them.
  if (polyhedra) points = make_points<dim>(lattice.cell_vertices);
  vtkNew<vtkUnstructuredGrid> grid;
  std::vector<int> node_index, phase, particle;
  std::vector<Mat<dim>> stress;
  vtkNew<vtkIdList> ids;
  std::vector<vtkIdType> faces, corners;
  for (std::size_t a = 0; a < m; ++a) {
    ids->Reset();
    if (polyhedra) {
      const std::vector<int>& stream = lattice.node_cell_faces[a];
      if (stream.empty() || stream[0] < 4) continue;
      faces.assign(stream.begin() + 1, stream.end());
      corners.clear();
      for (std::size_t k = 0; k < faces.size(); k += std::size_t(faces[k]) + 1)
        corners.insert(corners.end(), faces.begin() + long(k) + 1,
                       faces.begin() + long(k) + 1 + faces[k]);
      std::sort(corners.begin(), corners.end());
      corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
      grid->InsertNextCell(VTK_POLYHEDRON, vtkIdType(corners.size()), corners.data(),
                           vtkIdType(stream[0]), faces.data());
    } else if (polygons) {
      const auto& cell = lattice.node_cell[a];
      if (cell.size() < 3) continue;
      for (const auto& corner : cell) {
        const vtkIdType id = points->GetNumberOfPoints();
        points->InsertNextPoint(corner[0], corner[1], 0.0);
        ids->InsertNextId(id);
      }
      grid->InsertNextCell(VTK_POLYGON, ids);
    } else {
      const vtkIdType id = points->GetNumberOfPoints();
      const Vec<dim>& x = lattice.node_position[a];
      points->InsertNextPoint(x[0], x[1], dim == 3 ? x[dim - 1] : 0.0);
      ids->InsertNextId(id);
      grid->InsertNextCell(VTK_VERTEX, ids);
    }
    node_index.push_back(static_cast<int>(a));
    phase.push_back(static_cast<int>(lattice.node_phase[a]));
    particle.push_back(lattice.node_particle[a]);
    if (solution) stress.push_back(solution->node_stress[a]);
  }
  grid->SetPoints(points);
  grid->GetCellData()->AddArray(int_array("node_index", node_index));
  grid->GetCellData()->AddArray(int_array("node_phase", phase));
  grid->GetCellData()->AddArray(int_array("node_particle", particle));
  if (solution) {
    const std::size_t n = stress.size();
    std::vector<double> pressure(n);
    for (std::size_t c = 0; c < n; ++c) pressure[c] = -stress[c].trace() / dim;
    grid->GetCellData()->SetTensors(tensor_array<dim>("node_stress", stress));
    // The components as scalars (ParaView colours by them without a calculator): xx, yy, xy
    // in 2D; xx, yy, zz, xy, xz, yz in 3D (z vertical).
    using Pair = std::array<int, 2>;
    const std::vector<Pair> components =
        dim == 2 ? std::vector<Pair>{{0, 0}, {1, 1}, {0, 1}}
                 : std::vector<Pair>{{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (const auto& [i, j] : components) {
      std::vector<double> component(n);
      for (std::size_t c = 0; c < n; ++c) component[c] = stress[c](i, j);
      grid->GetCellData()->AddArray(
          scalar_array(std::string("stress_") + "xyz"[i] + "xyz"[j], component));
    }
    grid->GetCellData()->SetScalars(scalar_array("pressure", pressure));
  }
  for (const auto& [name, values] : node_scalars) {
    std::vector<double> kept;
    kept.reserve(node_index.size());
    for (int a : node_index) kept.push_back(values[std::size_t(a)]);
    grid->GetCellData()->AddArray(scalar_array(name, kept));
  }
  write_atomically<vtkXMLUnstructuredGridWriter>(path, grid);
}

template <int dim>
void write_particles_vtp(const std::string& path, const Packing<dim>& packing,
                         const std::map<std::string, std::vector<double>>& scalar_arrays,
                         const std::map<std::string, std::vector<Vec<dim>>>& vector_arrays) {
  const std::size_t n = packing.size();
  require_size(path, "radius", packing.radius.size(), n);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points<dim>(packing.center));
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < n; ++i) {
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  poly->SetVerts(verts);
  poly->GetPointData()->SetScalars(scalar_array("radius", packing.radius));
  if (packing.id.size() == n) poly->GetPointData()->AddArray(int_array("id", packing.id));
  if (packing.label.size() == n) poly->GetPointData()->AddArray(int_array("label", packing.label));
  for (const auto& [name, values] : scalar_arrays) {
    require_size(path, name, values.size(), n);
    poly->GetPointData()->AddArray(scalar_array(name, values));
  }
  for (const auto& [name, values] : vector_arrays) {
    require_size(path, name, values.size(), n);
    poly->GetPointData()->AddArray(vector_array(name, values));
  }
  write_atomically<vtkXMLPolyDataWriter>(path, poly);
}

template <int dim>
void write_contacts_vtp(const std::string& path, const Packing<dim>& packing,
                        const ContactNetwork<dim>& network) {
  const std::size_t c = network.size();
  require_size(path, "branch", network.branch.size(), c);
  require_size(path, "normal_force", network.normal_force.size(), c);
  require_size(path, "tangential_force", network.tangential_force.size(), c);
  require_size(path, "kind", network.kind.size(), c);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(2 * c));
  vtkNew<vtkCellArray> lines;
  std::vector<int> particle_i(c), particle_j(c);
  for (std::size_t k = 0; k < c; ++k) {
    const int i = network.pairs[k][0];
    if (i < 0 || static_cast<std::size_t>(i) >= packing.size())
      throw std::invalid_argument(path + ": contact " + std::to_string(k) + " names particle " +
                                  std::to_string(i) + " of a packing of " +
                                  std::to_string(packing.size()));
    const Vec<dim> start = packing.center[i];
    set_point<dim>(points, 2 * k, start);
    set_point<dim>(points, 2 * k + 1, Vec<dim>(start + network.branch[k]));
    const vtkIdType ids[2] = {static_cast<vtkIdType>(2 * k), static_cast<vtkIdType>(2 * k + 1)};
    lines->InsertNextCell(2, ids);
    particle_i[k] = i;
    particle_j[k] = network.pairs[k][1];
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetCellData()->SetScalars(scalar_array("normal_force", network.normal_force));
  poly->GetCellData()->AddArray(vector_array("tangential_force", network.tangential_force));
  poly->GetCellData()->AddArray(int_array("kind", codes(network.kind)));
  poly->GetCellData()->AddArray(int_array("particle_i", particle_i));
  poly->GetCellData()->AddArray(int_array("particle_j", particle_j));
  write_atomically<vtkXMLPolyDataWriter>(path, poly);
}

namespace {
std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
}  // namespace

// Hand-written: VTK has no writer for a collection of files already on disk (vtkXMLCollection-
// Writer writes the datasets themselves), and the format is five lines of XML.
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  for (const auto& e : entries)
    out << "    <DataSet timestep=\"" << std::setprecision(17) << e.time << "\" group=\"\" part=\""
        << e.part << "\" file=\"" << xml_escape(e.file) << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  {
    std::ofstream probe(partial_path(path), std::ios::binary);
    require_input(static_cast<bool>(probe), "cannot create the VTK file " + partial_path(path) +
                                                ": expected a writable directory");
  }
  write_text_file_atomically(path, out.str());
}

#define FORCECHAIN_IO_INSTANTIATE(D)                                                       \
  template void write_lattice_vtu<D>(const std::string&, const LatticeGeometry<D>&,        \
                                     const LatticeSolution<D>*);                           \
  template void write_cells_vtu<D>(const std::string&, const LatticeGeometry<D>&,          \
                                   const LatticeSolution<D>*,                              \
                                   const std::map<std::string, std::vector<double>>&);     \
  template void write_particles_vtp<D>(const std::string&, const Packing<D>&,              \
                                       const std::map<std::string, std::vector<double>>&,  \
                                       const std::map<std::string, std::vector<Vec<D>>>&); \
  template void write_contacts_vtp<D>(const std::string&, const Packing<D>&,               \
                                      const ContactNetwork<D>&);
FORCECHAIN_IO_INSTANTIATE(2)
FORCECHAIN_IO_INSTANTIATE(3)
#undef FORCECHAIN_IO_INSTANTIATE

}  // namespace forcechain::io
