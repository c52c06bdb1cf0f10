#include "io/results_file.h"

#include <stdexcept>

#include "core/errors.h"

namespace forcechain::io {

namespace {

// Units as written in the `units` attribute: SI symbols, "1" for dimensionless values,
// indices and codes.
constexpr const char* metre = "m";
constexpr const char* newton = "N";
constexpr const char* newton_metre = "N*m";
constexpr const char* pascal = "Pa";
constexpr const char* radian = "rad";
constexpr const char* one = "1";

template <class Vector>
std::vector<double> flatten(const std::vector<Vector>& vectors) {
  std::vector<double> flat;
  flat.reserve(vectors.size() * Vector::SizeAtCompileTime);
  for (const auto& v : vectors)
    for (int k = 0; k < Vector::SizeAtCompileTime; ++k) flat.push_back(v[k]);
  return flat;
}

template <int dim>
std::vector<double> flatten_tensors(const std::vector<Mat<dim>>& tensors) {
  std::vector<double> flat;
  flat.reserve(tensors.size() * dim * dim);
  for (const auto& t : tensors)
    for (int r = 0; r < dim; ++r)
      for (int c = 0; c < dim; ++c) flat.push_back(t(r, c));  // row-major
  return flat;
}

template <class Enum>
std::vector<int> codes(const std::vector<Enum>& values) {
  std::vector<int> out;
  out.reserve(values.size());
  for (auto v : values) out.push_back(static_cast<int>(v));
  return out;
}

template <typename T>
std::vector<T> flatten_pairs(const std::vector<std::array<T, 2>>& pairs) {
  std::vector<T> out;
  out.reserve(2 * pairs.size());
  for (const auto& p : pairs) {
    out.push_back(p[0]);
    out.push_back(p[1]);
  }
  return out;
}

template <int dim>
std::vector<double> to_std(const Vec<dim>& v) {
  return std::vector<double>(v.data(), v.data() + dim);
}

std::string volume_units(int dim) { return dim == 2 ? "m^2" : "m^3"; }

template <int dim>
std::vector<Vec<dim>> unflatten(const Array<double>& a) {
  std::vector<Vec<dim>> out(a.rows());
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < dim; ++k) out[i][k] = a.values[i * dim + k];
  return out;
}

/// Checks a dataset's shape is rows × cols (cols == 1: 1-D), naming the file and the dataset.
template <class T>
void require_shape(const H5File& file, const std::string& dataset, const Array<T>& a,
                   std::size_t rows, std::size_t cols) {
  const bool ok = cols == 1 ? (a.shape.size() == 1 && a.shape[0] == rows)
                            : (a.shape.size() == 2 && a.shape[0] == rows && a.shape[1] == cols);
  if (ok) return;
  std::string found;
  for (std::size_t k = 0; k < a.shape.size(); ++k)
    found += (k ? "×" : "") + std::to_string(a.shape[k]);
  throw InputError(file.path() + ": dataset " + dataset + " has shape " + found + ", expected " +
                   std::to_string(rows) + (cols == 1 ? "" : "×" + std::to_string(cols)));
}

}  // namespace

template <int dim>
void write_packing(H5File& file, const Packing<dim>& packing, const std::string& group) {
  const std::size_t n = packing.size();
  file.create_group(group);
  file.write(group + "/center", flatten(packing.center), n, dim, metre);
  file.write(group + "/radius", packing.radius, n, 1, metre);
  if (!packing.id.empty()) file.write(group + "/id", packing.id, packing.id.size(), 1, one);
  if (!packing.label.empty())
    file.write(group + "/label", packing.label, packing.label.size(), 1, one);
  file.write_attribute(group, "box_min", to_std<dim>(packing.box.min));
  file.write_attribute(group, "box_max", to_std<dim>(packing.box.max));
  file.write_attribute(group, "periodic",
                       std::vector<bool>(packing.box.periodic.begin(), packing.box.periodic.end()));
}

template <int dim>
void write_lattice(H5File& file, const LatticeGeometry<dim>& lattice, const std::string& group) {
  const std::size_t m = lattice.nodes(), b = lattice.bonds();
  file.create_group(group);
  file.write(group + "/node_position", flatten(lattice.node_position), m, dim, metre);
  file.write(group + "/node_phase", codes(lattice.node_phase), m, 1, one);
  file.write(group + "/node_particle", lattice.node_particle, m, 1, one);
  file.write(group + "/node_volume", lattice.node_volume, m, 1, volume_units(dim));
  file.write(group + "/bond_nodes", flatten_pairs(lattice.bond_nodes), b, 2, one);
  file.write(group + "/bond_kind", codes(lattice.bond_kind), b, 1, one);
  file.write(group + "/bond_length", lattice.bond_length, b, 1, metre);
  file.write(group + "/bond_area", lattice.bond_area, b, 1, "m^2");
  file.write_attribute(group, "thickness", lattice.thickness);
  file.write_attribute(group, "domain_volume", lattice.volume());
  file.write_attribute(group, "domain_volume_error", lattice.domain_volume_error);
  file.write_attribute(group, "hole_radius", lattice.hole_radius);
  file.write_attribute(group, "disk_radius", lattice.disk_radius);
  file.write_attribute(group, "load_arc", lattice.load_arc);
  file.write_attribute(group, "box_min", to_std<dim>(lattice.box.min));
  file.write_attribute(group, "box_max", to_std<dim>(lattice.box.max));
  // Beyond the schema: what a later run needs to take this lattice as its Input. A lattice
  // without them (built by hand) is written without them.
  const bool cells = dim == 2 ? lattice.node_cell.size() == m
                              : lattice.node_cell_faces.size() == m &&
                                    lattice.bond_facet_second_moment.size() == b;
  if (lattice.bond_is_contact.size() == b && lattice.bond_facet_center.size() == b &&
      lattice.bond_facet_inertia.size() == b && cells) {
    std::vector<int> contact(lattice.bond_is_contact.begin(), lattice.bond_is_contact.end());
    file.write(group + "/bond_is_contact", contact, b, 1, one);
    file.write(group + "/bond_facet_center", flatten(lattice.bond_facet_center), b, dim, metre);
    file.write(group + "/bond_facet_inertia", lattice.bond_facet_inertia, b, 1, "m^4");
    file.write(group + "/node_bridge", lattice.node_bridge, lattice.node_bridge.size(), 1, one);
    file.write(group + "/bridge_pairs", flatten_pairs(lattice.bridge_pairs),
               lattice.bridge_pairs.size(), 2, one);
    file.write_attribute(group, "bridge_width_factor", lattice.bridge_width_factor);
    if constexpr (dim == 2) {
      std::vector<long long> offsets{0};
      std::vector<Vec<dim>> vertices;
      for (const auto& cell : lattice.node_cell) {
        vertices.insert(vertices.end(), cell.begin(), cell.end());
        offsets.push_back(static_cast<long long>(vertices.size()));
      }
      file.write(group + "/node_cell_offsets", offsets, offsets.size(), 1, one);
      file.write(group + "/node_cell_vertices", flatten(vertices), vertices.size(), dim, metre);
    } else {
      // Each cell's VTK face stream, concatenated, over the shared cell vertices.
      std::vector<long long> offsets{0};
      std::vector<int> streams;
      for (const auto& stream : lattice.node_cell_faces) {
        streams.insert(streams.end(), stream.begin(), stream.end());
        offsets.push_back(static_cast<long long>(streams.size()));
      }
      file.write(group + "/node_cell_face_offsets", offsets, offsets.size(), 1, one);
      file.write(group + "/node_cell_faces", streams, streams.size(), 1, one);
      file.write(group + "/cell_vertices", flatten(lattice.cell_vertices),
                 lattice.cell_vertices.size(), dim, metre);
      file.write(group + "/bond_facet_second_moment",
                 flatten_tensors<dim>(lattice.bond_facet_second_moment), b, dim * dim, "m^4");
    }
  }
  if (lattice.bond_particle_length.size() == b)
    file.write(group + "/bond_particle_length", flatten_pairs(lattice.bond_particle_length), b, 2,
               metre);
  for (const auto& [name, nodes] : lattice.boundary_nodes)
    file.write(group + "/boundary/" + name, nodes, nodes.size(), 1, one);
}

template <int dim>
LatticeGeometry<dim> read_lattice(const H5File& file, const std::string& group) {
  const std::string source = file.path();
  const std::string cells = dim == 2 ? "node_cell_offsets" : "node_cell_face_offsets";
  require_input(file.exists(group + "/" + cells),
                source + ": " + group + " is missing or lacks " + cells +
                    " (expected a lattice written by this version of forcechain's lattice "
                    "stage)");
  LatticeGeometry<dim> g;
  const auto position = file.read<double>(group + "/node_position");
  const std::size_t m = position.rows();
  require_shape(file, group + "/node_position", position, m, dim);
  g.node_position = unflatten<dim>(position);
  auto read_int = [&](const std::string& name, std::size_t rows, std::size_t cols) {
    const auto a = file.read<int>(group + "/" + name);
    require_shape(file, group + "/" + name, a, rows, cols);
    return a.values;
  };
  auto read_double = [&](const std::string& name, std::size_t rows, std::size_t cols) {
    const auto a = file.read<double>(group + "/" + name);
    require_shape(file, group + "/" + name, a, rows, cols);
    return a;
  };
  for (int phase : read_int("node_phase", m, 1)) {
    require_input(phase >= 0 && phase <= 2, source + ": node_phase holds " + std::to_string(phase));
    g.node_phase.push_back(static_cast<NodePhase>(phase));
  }
  g.node_particle = read_int("node_particle", m, 1);
  g.node_volume = read_double("node_volume", m, 1).values;
  const auto bond_nodes = file.read<int>(group + "/bond_nodes");
  const std::size_t b = bond_nodes.rows();
  require_shape(file, group + "/bond_nodes", bond_nodes, b, 2);
  for (std::size_t k = 0; k < b; ++k) {
    const int i = bond_nodes.values[2 * k], j = bond_nodes.values[2 * k + 1];
    require_input(i >= 0 && j >= 0 && std::size_t(i) < m && std::size_t(j) < m,
                  source + ": bond " + std::to_string(k) + " joins nodes outside 0.." +
                      std::to_string(m - 1));
    g.bond_nodes.push_back({i, j});
  }
  for (int kind : read_int("bond_kind", b, 1)) {
    require_input(kind >= 1 && kind <= 3, source + ": bond_kind holds " + std::to_string(kind));
    g.bond_kind.push_back(static_cast<BondKind>(kind));
  }
  for (int c : read_int("bond_is_contact", b, 1)) g.bond_is_contact.push_back(c != 0);
  g.bond_length = read_double("bond_length", b, 1).values;
  g.bond_area = read_double("bond_area", b, 1).values;
  g.bond_facet_center = unflatten<dim>(read_double("bond_facet_center", b, dim));
  g.bond_facet_inertia = read_double("bond_facet_inertia", b, 1).values;
  if (file.exists(group + "/bond_particle_length")) {
    const auto lengths = read_double("bond_particle_length", b, 2).values;
    for (std::size_t k = 0; k < b; ++k)
      g.bond_particle_length.push_back({lengths[2 * k], lengths[2 * k + 1]});
  }
  const auto node_bridge = file.read<int>(group + "/node_bridge");
  g.node_bridge = node_bridge.values;
  const auto bridges = file.read<int>(group + "/bridge_pairs");
  for (std::size_t k = 0; k + 1 < bridges.values.size(); k += 2)
    g.bridge_pairs.push_back({bridges.values[k], bridges.values[k + 1]});
  g.bridge_width_factor = file.read_double_attribute(group, "bridge_width_factor").at(0);
  g.thickness = file.read_double_attribute(group, "thickness").at(0);
  if (file.has_attribute(group, "domain_volume")) {  // files before the circular shapes lack it
    g.domain_volume = file.read_double_attribute(group, "domain_volume").at(0);
    g.domain_volume_error = file.read_double_attribute(group, "domain_volume_error").at(0);
    g.hole_radius = file.read_double_attribute(group, "hole_radius").at(0);
    g.disk_radius = file.read_double_attribute(group, "disk_radius").at(0);
    g.load_arc = file.read_double_attribute(group, "load_arc").at(0);
  }
  const auto box_min = file.read_double_attribute(group, "box_min");
  const auto box_max = file.read_double_attribute(group, "box_max");
  require_input(box_min.size() == dim && box_max.size() == dim,
                source + ": " + group + " box has the wrong dimension");
  for (int k = 0; k < dim; ++k) {
    g.box.min[k] = box_min[k];
    g.box.max[k] = box_max[k];
  }
  const auto offsets = file.read<long long>(group + "/" + cells);
  require_shape(file, group + "/" + cells, offsets, m + 1, 1);
  if constexpr (dim == 2) {
    const auto vertices = unflatten<dim>(file.read<double>(group + "/node_cell_vertices"));
    require_input(offsets.values.back() == static_cast<long long>(vertices.size()),
                  source + ": node_cell_offsets and node_cell_vertices disagree");
    g.node_cell.resize(m);
    for (std::size_t a = 0; a < m; ++a)
      g.node_cell[a].assign(vertices.begin() + offsets.values[a],
                            vertices.begin() + offsets.values[a + 1]);
  } else {
    g.cell_vertices = unflatten<dim>(file.read<double>(group + "/cell_vertices"));
    const auto streams = file.read<int>(group + "/node_cell_faces").values;
    require_input(offsets.values.back() == static_cast<long long>(streams.size()),
                  source + ": node_cell_face_offsets and node_cell_faces disagree");
    for (int v : streams)
      require_input(v >= 0, source + ": node_cell_faces holds " + std::to_string(v));
    g.node_cell_faces.resize(m);
    for (std::size_t a = 0; a < m; ++a)
      g.node_cell_faces[a].assign(streams.begin() + offsets.values[a],
                                  streams.begin() + offsets.values[a + 1]);
    const auto moments = read_double("bond_facet_second_moment", b, dim * dim).values;
    g.bond_facet_second_moment.resize(b);
    for (std::size_t k = 0; k < b; ++k)
      for (int r = 0; r < dim; ++r)
        for (int c = 0; c < dim; ++c)
          g.bond_facet_second_moment[k](r, c) = moments[k * 9 + r * 3 + c];
  }
  if (file.exists(group + "/boundary"))
    for (const auto& name : file.members(group + "/boundary")) {
      const auto set = file.read<int>(group + "/boundary/" + name);
      for (int node : set.values)
        require_input(node >= 0 && std::size_t(node) < m,
                      source + ": boundary set " + name + " holds node " + std::to_string(node));
      g.boundary_nodes[name] = set.values;
    }
  return g;
}

template <int dim>
LatticeGeometry<dim> read_lattice_h5(const std::string& path) {
  return read_lattice<dim>(H5File::open_read(path), "/lattice");
}

template <int dim>
void write_lem(H5File& file, const LatticeSolution<dim>& solution, const std::string& group) {
  constexpr int rot = LatticeSolution<dim>::rotations;
  file.create_group(group);
  file.write(group + "/displacement", flatten(solution.displacement), solution.displacement.size(),
             dim, metre);
  // M×1 in 2D is written 2-D (not 1-D) as the schema says: the rotation is a vector.
  file.write(group + "/rotation", flatten(solution.rotation),
             std::vector<std::size_t>{solution.rotation.size(), std::size_t{rot}}, radian);
  file.write(group + "/bond_force", flatten(solution.bond_force), solution.bond_force.size(), dim,
             newton);
  file.write(group + "/bond_moment", flatten(solution.bond_moment),
             std::vector<std::size_t>{solution.bond_moment.size(), std::size_t{rot}}, newton_metre);
  file.write(group + "/node_stress", flatten_tensors<dim>(solution.node_stress),
             std::vector<std::size_t>{solution.node_stress.size(), dim, dim}, pascal);
  file.write_attribute(group, "iterations", static_cast<long long>(solution.iterations));
  file.write_attribute(group, "relative_residual", solution.relative_residual);
  file.write_attribute(group, "converged", solution.converged);
  file.write_attribute(group, "elastic_energy", solution.elastic_energy);
  file.write_attribute(group, "mean_stress", flatten_tensors<dim>({solution.mean_stress}));
}

template <int dim>
void write_contacts(H5File& file, const ContactNetwork<dim>& network, const std::string& group) {
  const std::size_t c = network.size();
  file.create_group(group);
  file.write(group + "/pairs", flatten_pairs(network.pairs), c, 2, one);
  file.write(group + "/point", flatten(network.point), c, dim, metre);
  file.write(group + "/normal", flatten(network.normal), c, dim, one);
  file.write(group + "/branch", flatten(network.branch), c, dim, metre);
  file.write(group + "/normal_force", network.normal_force, c, 1, newton);
  file.write(group + "/tangential_force", flatten(network.tangential_force), c, dim, newton);
  file.write(group + "/kind", codes(network.kind), c, 1, one);
}

template <int dim>
void write_results(const std::string& path, const ResultsView<dim>& view) {
  if (view.solution && !view.lattice)
    throw std::invalid_argument("write_results(" + path + "): an LEM solution needs its lattice");
  if (view.solution) {
    const auto& s = *view.solution;
    const std::size_t m = view.lattice->nodes(), b = view.lattice->bonds();
    if (s.displacement.size() != m || s.rotation.size() != m || s.node_stress.size() != m ||
        s.bond_force.size() != b || s.bond_moment.size() != b)
      throw std::invalid_argument("write_results(" + path + "): the LEM solution's sizes (" +
                                  std::to_string(s.displacement.size()) + " nodes, " +
                                  std::to_string(s.bond_force.size()) +
                                  " bonds) differ from the lattice's (" + std::to_string(m) + ", " +
                                  std::to_string(b) + ")");
  }
  H5File file = H5File::create(path);
  file.write_attribute("/", "dim", static_cast<long long>(dim));
  if (view.packing) write_packing(file, *view.packing);
  if (view.lattice) write_lattice(file, *view.lattice);
  if (view.solution) write_lem(file, *view.solution);
  for (const auto& [method, network] : view.contacts)
    if (network) write_contacts(file, *network, "/contacts/" + method);
  for (const auto& [method, phases] : view.contact_phases)
    if (phases) write_phase_contacts(file, *phases, "/contacts/" + method + "/phases");
  for (const auto& extra : view.write_extra)
    if (extra) extra(file);
  file.commit();
}

template <int dim>
Packing<dim> read_packing(const H5File& file, const std::string& group) {
  const std::string source = file.path();
  require_input(file.exists(group), source + ": group " + group +
                                        " is missing (expected a packing written by forcechain)");
  const std::string center_name = group + "/center";
  const auto center = file.read<double>(center_name);
  require_input(center.shape.size() == 2 && center.shape[1] == static_cast<std::size_t>(dim),
                source + ": dataset " + center_name + " has " +
                    (center.shape.size() == 2 ? std::to_string(center.shape[1]) + " columns"
                                              : "rank " + std::to_string(center.shape.size())) +
                    ", expected a " + std::to_string(dim) + "D packing (N×" + std::to_string(dim) +
                    ")");
  const std::size_t n = center.rows();
  const auto radius = file.read<double>(group + "/radius");
  require_shape(file, group + "/radius", radius, n, 1);

  Packing<dim> packing;
  packing.center = unflatten<dim>(center);
  packing.radius = radius.values;
  if (file.exists(group + "/id")) {
    auto id = file.read<int>(group + "/id");
    require_shape(file, group + "/id", id, n, 1);
    packing.id = id.values;
  }
  if (file.exists(group + "/label")) {
    auto label = file.read<int>(group + "/label");
    require_shape(file, group + "/label", label, n, 1);
    packing.label = label.values;
  }
  const auto box_min = file.read_double_attribute(group, "box_min");
  const auto box_max = file.read_double_attribute(group, "box_max");
  require_input(box_min.size() == dim && box_max.size() == dim,
                source + ": attributes box_min/box_max of " + group + " have " +
                    std::to_string(box_min.size()) + " components, expected " +
                    std::to_string(dim));
  for (int k = 0; k < dim; ++k) {
    packing.box.min[k] = box_min[k];
    packing.box.max[k] = box_max[k];
  }
  if (file.has_attribute(group, "periodic")) {
    const auto periodic = file.read_bool_attribute(group, "periodic");
    require_input(periodic.size() == dim, source + ": attribute periodic of " + group + " has " +
                                              std::to_string(periodic.size()) +
                                              " components, expected " + std::to_string(dim));
    for (int k = 0; k < dim; ++k) packing.box.periodic[k] = periodic[k];
  }
  validate_packing(packing, source);
  return packing;
}

template <int dim>
Packing<dim> read_packing_h5(const std::string& path) {
  const H5File file = H5File::open_read(path);
  return read_packing<dim>(file, "/packing");
}

template <int dim>
ContactNetwork<dim> read_contacts(const H5File& file, const std::string& group,
                                  const std::string& method) {
  const std::string path = file.path();
  require_input(file.exists(group), path + ": group " + group + " is missing");
  const auto pairs = file.read<int>(group + "/pairs");
  const std::size_t c = pairs.rows();
  require_shape(file, group + "/pairs", pairs, c, 2);
  const auto point = file.read<double>(group + "/point");
  const auto normal = file.read<double>(group + "/normal");
  const auto branch = file.read<double>(group + "/branch");
  const auto normal_force = file.read<double>(group + "/normal_force");
  const auto tangential = file.read<double>(group + "/tangential_force");
  const auto kind = file.read<int>(group + "/kind");
  require_shape(file, group + "/point", point, c, dim);
  require_shape(file, group + "/normal", normal, c, dim);
  require_shape(file, group + "/branch", branch, c, dim);
  require_shape(file, group + "/normal_force", normal_force, c, 1);
  require_shape(file, group + "/tangential_force", tangential, c, dim);
  require_shape(file, group + "/kind", kind, c, 1);
  ContactNetwork<dim> network;
  network.method = method;
  for (std::size_t k = 0; k < c; ++k)
    network.pairs.push_back({pairs.values[2 * k], pairs.values[2 * k + 1]});
  network.point = unflatten<dim>(point);
  network.normal = unflatten<dim>(normal);
  network.branch = unflatten<dim>(branch);
  network.normal_force = normal_force.values;
  network.tangential_force = unflatten<dim>(tangential);
  for (int k : kind.values) {
    require_input(k >= 0 && k <= 3, path + ": dataset " + group + "/kind has the value " +
                                        std::to_string(k) + ", expected 0..3");
    network.kind.push_back(static_cast<ContactKind>(k));
  }
  return network;
}

template <int dim>
ContactNetwork<dim> read_contacts_h5(const std::string& path, const std::string& method) {
  return read_contacts<dim>(H5File::open_read(path), "/contacts/" + method, method);
}

template <int dim>
void write_phase_contacts(H5File& file, const std::vector<PhaseContactNetwork<dim>>& phases,
                          const std::string& group) {
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const auto& p = phases[k];
    const std::string g = group + "/" + std::to_string(k);
    write_contacts(file, p.network, g);
    file.write_attribute(g, "protocol", p.protocol);
    file.write_attribute(g, "protocol_index", static_cast<long long>(p.protocol_index));
    file.write_attribute(g, "phase", p.phase);
    file.write_attribute(g, "friction", p.friction);
    file.write_attribute(g, "converged", p.converged);
    file.write_attribute(g, "steps", p.steps);
    file.write_attribute(g, "solid_fraction", p.solid_fraction);
    file.write_attribute(g, "pressure", p.pressure);
  }
}

template <int dim>
std::vector<PhaseContactNetwork<dim>> read_phase_contacts(const H5File& file,
                                                          const std::string& group,
                                                          const std::string& method) {
  std::vector<PhaseContactNetwork<dim>> phases;
  for (std::size_t k = 0;; ++k) {
    const std::string g = group + "/" + std::to_string(k);
    if (!file.exists(g)) break;
    PhaseContactNetwork<dim> p;
    p.network = read_contacts<dim>(file, g, method);
    p.protocol = file.read_string_attribute(g, "protocol");
    p.protocol_index = static_cast<int>(file.read_integer_attribute(g, "protocol_index").at(0));
    p.phase = file.read_string_attribute(g, "phase");
    p.friction = file.read_double_attribute(g, "friction").at(0);
    p.converged = file.read_bool_attribute(g, "converged").at(0);
    p.steps = file.read_integer_attribute(g, "steps").at(0);
    p.solid_fraction = file.read_double_attribute(g, "solid_fraction").at(0);
    p.pressure = file.read_double_attribute(g, "pressure").at(0);
    phases.push_back(std::move(p));
  }
  return phases;
}

#define FORCECHAIN_IO_INSTANTIATE(D)                                                         \
  template void write_results<D>(const std::string&, const ResultsView<D>&);                 \
  template void write_packing<D>(H5File&, const Packing<D>&, const std::string&);            \
  template void write_lattice<D>(H5File&, const LatticeGeometry<D>&, const std::string&);    \
  template void write_lem<D>(H5File&, const LatticeSolution<D>&, const std::string&);        \
  template void write_contacts<D>(H5File&, const ContactNetwork<D>&, const std::string&);    \
  template Packing<D> read_packing_h5<D>(const std::string&);                                \
  template LatticeGeometry<D> read_lattice_h5<D>(const std::string&);                        \
  template LatticeGeometry<D> read_lattice<D>(const H5File&, const std::string&);            \
  template Packing<D> read_packing<D>(const H5File&, const std::string&);                    \
  template ContactNetwork<D> read_contacts_h5<D>(const std::string&, const std::string&);    \
  template ContactNetwork<D> read_contacts<D>(const H5File&, const std::string&,             \
                                              const std::string&);                           \
  template void write_phase_contacts<D>(H5File&, const std::vector<PhaseContactNetwork<D>>&, \
                                        const std::string&);                                 \
  template std::vector<PhaseContactNetwork<D>> read_phase_contacts<D>(                       \
      const H5File&, const std::string&, const std::string&);
FORCECHAIN_IO_INSTANTIATE(2)
FORCECHAIN_IO_INSTANTIATE(3)
#undef FORCECHAIN_IO_INSTANTIATE

}  // namespace forcechain::io
