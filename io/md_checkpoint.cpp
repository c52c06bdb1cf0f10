#include "io/md_checkpoint.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/errors.h"
#include "io/results_file.h"

namespace forcechain::io {

namespace {

constexpr const char* checkpoint_format = "forcechain-md-checkpoint";
// Version 2: the particles, the cell and walls and the contact state in groups of their own
// (version 1 files are still read).
constexpr long long checkpoint_version = 2;
constexpr std::size_t any_rows = std::numeric_limits<std::size_t>::max();

// Units as in results.h5: SI symbols, "1" for dimensionless values, indices, codes and flags.
constexpr const char* metre = "m";
constexpr const char* one = "1";

std::string join(const std::string& group, const std::string& name) { return group + "/" + name; }
std::string object_of(const std::string& group) { return group.empty() ? "/" : group; }
std::string count(std::size_t k) { return std::to_string(k); }

template <class Vector>
std::vector<double> flatten(const std::vector<Vector>& vectors) {
  constexpr int n = Vector::SizeAtCompileTime;
  std::vector<double> flat;
  flat.reserve(vectors.size() * n);
  for (const auto& v : vectors)
    for (int k = 0; k < n; ++k) flat.push_back(v[k]);
  return flat;
}

template <int dim>
std::vector<double> flatten_matrix(const Mat<dim>& m) {
  std::vector<double> flat;
  for (int r = 0; r < dim; ++r)
    for (int c = 0; c < dim; ++c) flat.push_back(m(r, c));  // row-major
  return flat;
}

template <class Vector>
std::vector<double> to_std(const Vector& v) {
  return std::vector<double>(v.data(), v.data() + Vector::SizeAtCompileTime);
}

template <std::size_t n>
std::vector<bool> to_std(const std::array<bool, n>& flags) {
  return std::vector<bool>(flags.begin(), flags.end());
}

/// A default history: every bit of every double zero and both flags false (−0.0 is not
/// default: it is stored, so that the restored state has the same bits).
bool all_zero_bits(const double* values, int n) {
  for (int k = 0; k < n; ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, values + k, sizeof bits);
    if (bits != 0) return false;
  }
  return true;
}

template <int dim>
bool is_default(const ContactHistory<dim>& h) {
  return !h.tangential.sliding && !h.rolling.rolling &&
         all_zero_bits(h.tangential.spring.data(), dim) &&
         all_zero_bits(h.tangential.normal.data(), dim) &&
         all_zero_bits(h.rolling.moment.data(), angular_dim<dim>);
}

template <int dim>
void write_histories(H5File& file, const std::string& group,
                     const std::vector<ContactHistory<dim>>& histories) {
  constexpr int a = angular_dim<dim>;
  const std::size_t n = histories.size();
  std::vector<Vec<dim>> spring, normal;
  std::vector<AngularVec<dim>> moment;
  std::vector<int> sliding, rolling;
  for (const auto& h : histories) {
    spring.push_back(h.tangential.spring);
    normal.push_back(h.tangential.normal);
    sliding.push_back(h.tangential.sliding ? 1 : 0);
    moment.push_back(h.rolling.moment);
    rolling.push_back(h.rolling.rolling ? 1 : 0);
  }
  file.write(join(group, "tangential_spring"), flatten(spring), n, dim, "N");
  file.write(join(group, "tangential_normal"), flatten(normal), n, dim, one);
  file.write(join(group, "sliding"), sliding, n, 1, one);
  file.write(join(group, "rolling_moment"), flatten(moment), n, a, "N*m");
  file.write(join(group, "rolling"), rolling, n, 1, one);
}

template <class T>
std::vector<long long> to_long_long(const std::vector<T>& values) {
  return std::vector<long long>(values.begin(), values.end());
}

template <int dim>
void check_snapshot(const MdSnapshot<dim>& s) {
  const auto& p = s.particles;
  const std::size_t n = p.size();
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("md checkpoint: inconsistent snapshot: " + what);
  };
  require(p.velocity.size() == n && p.force.size() == n && p.angular_velocity.size() == n &&
              p.torque.size() == n && p.radius.size() == n && p.mass.size() == n &&
              p.inertia.size() == n && p.material.size() == n,
          "the particle arrays are not all of " + count(n) + " particles");
  require(s.history.size() == s.neighbours.pairs.size(),
          count(s.history.size()) + " contact histories for " + count(s.neighbours.pairs.size()) +
              " neighbour pairs");
}

}  // namespace

namespace {

template <int dim>
void write_particles(H5File& file, const std::string& pg, const ParticleState<dim>& p) {
  constexpr int a = angular_dim<dim>;
  const std::size_t n = p.size();
  file.create_group(pg);
  file.write(join(pg, "position"), flatten(p.position), n, dim, metre);
  file.write(join(pg, "velocity"), flatten(p.velocity), n, dim, "m/s");
  file.write(join(pg, "force"), flatten(p.force), n, dim, "N");
  file.write(join(pg, "angular_velocity"), flatten(p.angular_velocity), n, a, "1/s");
  file.write(join(pg, "torque"), flatten(p.torque), n, a, "N*m");
  file.write(join(pg, "radius"), p.radius, n, 1, metre);
  file.write(join(pg, "mass"), p.mass, n, 1, "kg");
  file.write(join(pg, "inertia"), p.inertia, n, 1, "kg*m^2");
  file.write(join(pg, "material"), p.material, n, 1, one);
  if (!p.clamp.empty()) file.write(join(pg, "clamp"), p.clamp, n, 1, one);  // platen particles
  if (!p.rotation_held.empty()) file.write(join(pg, "rotation_held"), p.rotation_held, n, 1, one);
}

template <int dim>
void write_cell(H5File& file, const std::string& cg, const CellState<dim>& s) {
  file.create_group(cg);
  file.write_attribute(cg, "box_min", to_std(s.box.min));
  file.write_attribute(cg, "box_max", to_std(s.box.max));
  file.write_attribute(cg, "periodic", to_std(s.box.periodic));
  file.write_attribute(cg, "lees_edwards_offset", s.lees_edwards_offset);
  file.write(join(cg, "velocity_gradient"), flatten_matrix<dim>(s.velocity_gradient), dim, dim,
             "1/s");
  const std::size_t w = s.walls.size();
  const std::string wg = join(cg, "walls");
  file.create_group(wg);
  std::vector<Vec<dim>> point, normal, velocity, force;
  std::vector<int> material, contacts;
  for (std::size_t k = 0; k < w; ++k) {
    const auto& wall = s.walls[k];
    point.push_back(wall.point);
    normal.push_back(wall.normal);
    velocity.push_back(wall.velocity);
    force.push_back(wall.force);
    material.push_back(wall.material);
    contacts.push_back(wall.contacts);
    file.write_attribute(wg, "name_" + count(k), wall.name);
  }
  file.write(join(wg, "point"), flatten(point), w, dim, metre);
  file.write(join(wg, "normal"), flatten(normal), w, dim, one);
  file.write(join(wg, "velocity"), flatten(velocity), w, dim, "m/s");
  file.write(join(wg, "force"), flatten(force), w, dim, "N");
  file.write(join(wg, "material"), material, w, 1, one);
  file.write(join(wg, "contacts"), contacts, w, 1, one);
}

template <int dim>
void write_md_contact_state(H5File& file, const std::string& g, const MdContactState<dim>& s) {
  constexpr int a = angular_dim<dim>;
  file.create_group(g);
  file.write_attribute(g, "method", "md");
  file.write_attribute(g, "wall_contact_force_sum", s.wall_contact_force_sum);
  file.write_attribute(g, "wall_contact_count", static_cast<long long>(s.wall_contact_count));
  file.write(join(g, "stress_moment"), flatten_matrix<dim>(s.stress_moment), dim, dim,
             dim == 2 ? "N" : "N*m");

  const auto& nb = s.neighbours;
  const std::size_t np = nb.pairs.size();
  const std::string ng = join(g, "neighbours");
  file.create_group(ng);
  std::vector<int> pi, pj, image;
  for (const auto& pair : nb.pairs) {
    pi.push_back(pair.i);
    pj.push_back(pair.j);
    image.insert(image.end(), pair.image.begin(), pair.image.end());
  }
  file.write(join(ng, "i"), pi, np, 1, one);
  file.write(join(ng, "j"), pj, np, 1, one);
  file.write(join(ng, "image"), image, np, dim, one);
  file.write(join(ng, "row_begin"), to_long_long(nb.row_begin), nb.row_begin.size(), 1, one);
  file.write(join(ng, "reference_position"), flatten(nb.reference_positions),
             nb.reference_positions.size(), dim, metre);
  file.write(join(ng, "reference_wrap"),
             std::vector<int>(nb.reference_wrap.begin(), nb.reference_wrap.end()), dim, 1, one);
  file.write_attribute(ng, "reference_box_min", to_std(nb.reference_box.min));
  file.write_attribute(ng, "reference_box_max", to_std(nb.reference_box.max));
  file.write_attribute(ng, "reference_periodic", to_std(nb.reference_box.periodic));
  file.write_attribute(ng, "reference_offset", nb.reference_offset);
  file.write_attribute(ng, "built", nb.built);
  file.write_attribute(ng, "candidate_checks", static_cast<long long>(nb.candidate_checks));
  file.write_attribute(ng, "builds", static_cast<long long>(nb.builds));
  file.write_attribute(ng, "levels", static_cast<long long>(nb.levels));

  const std::string hg = join(g, "contact_history");
  file.create_group(hg);
  write_histories<dim>(file, hg, s.history);

  // Wall histories are [wall][particle], nearly all default (a particle touches few walls):
  // only the others are stored, with their indices.
  const std::string whg = join(g, "wall_history");
  file.create_group(whg);
  std::vector<long long> sizes;
  std::vector<int> wall_index, particle_index;
  std::vector<ContactHistory<dim>> entries;
  for (std::size_t k = 0; k < s.wall_history.size(); ++k) {
    sizes.push_back(static_cast<long long>(s.wall_history[k].size()));
    for (std::size_t i = 0; i < s.wall_history[k].size(); ++i) {
      if (is_default<dim>(s.wall_history[k][i])) continue;
      wall_index.push_back(static_cast<int>(k));
      particle_index.push_back(static_cast<int>(i));
      entries.push_back(s.wall_history[k][i]);
    }
  }
  file.write(join(whg, "size"), sizes, sizes.size(), 1, one);
  file.write(join(whg, "wall"), wall_index, wall_index.size(), 1, one);
  file.write(join(whg, "particle"), particle_index, particle_index.size(), 1, one);
  write_histories<dim>(file, whg, entries);

  const std::size_t c = s.contacts.size();
  const std::string cg = join(g, "contacts");
  file.create_group(cg);
  std::vector<int> ci, cj;
  std::vector<Vec<dim>> cpoint, cnormal, cbranch, ctangential;
  std::vector<double> cnormal_force;
  std::vector<AngularVec<dim>> crolling;
  for (const auto& contact : s.contacts) {
    ci.push_back(contact.i);
    cj.push_back(contact.j);
    cpoint.push_back(contact.point);
    cnormal.push_back(contact.normal);
    cbranch.push_back(contact.branch);
    cnormal_force.push_back(contact.force.normal_force);
    ctangential.push_back(contact.force.tangential_force);
    crolling.push_back(contact.force.rolling_moment);
  }
  file.write(join(cg, "i"), ci, c, 1, one);
  file.write(join(cg, "j"), cj, c, 1, one);
  file.write(join(cg, "point"), flatten(cpoint), c, dim, metre);
  file.write(join(cg, "normal"), flatten(cnormal), c, dim, one);
  file.write(join(cg, "branch"), flatten(cbranch), c, dim, metre);
  file.write(join(cg, "normal_force"), cnormal_force, c, 1, "N");
  file.write(join(cg, "tangential_force"), flatten(ctangential), c, dim, "N");
  file.write(join(cg, "rolling_moment"), flatten(crolling), c, a, "N*m");

  const std::string ig = join(g, "interactions");
  file.create_group(ig);
  std::vector<long long> offsets{0};
  std::vector<double> values;
  for (const auto& state : s.interaction_states) {
    values.insert(values.end(), state.begin(), state.end());
    offsets.push_back(static_cast<long long>(values.size()));
  }
  file.write(join(ig, "offsets"), offsets, offsets.size(), 1, one);
  file.write(join(ig, "values"), values, values.size(), 1, one);
}

}  // namespace

template <int dim>
void write_md_snapshot(H5File& file, const MdSnapshot<dim>& s, const std::string& g) {
  check_snapshot(s);
  const std::string root = object_of(g);
  if (!g.empty()) file.create_group(g);
  file.write_attribute(root, "time", s.time);
  file.write_attribute(root, "steps", static_cast<long long>(s.steps));
  file.write_attribute(root, "friction_enabled", s.friction_enabled);
  write_particles<dim>(file, join(g, "particles"), s.particles);
  write_cell<dim>(file, join(g, "cell"), s);
  write_md_contact_state<dim>(file, join(g, "contact_state"), s);
}

namespace {

/// Reads datasets and attributes of one snapshot group, checking their shapes and naming the
/// file and the dataset in every error.
class SnapshotReader {
 public:
  SnapshotReader(const H5File& file, std::string group) : file_(file), group_(std::move(group)) {}

  std::string path(const std::string& name) const { return join(group_, name); }
  std::string object(const std::string& name) const {
    return name.empty() ? object_of(group_) : join(group_, name);
  }

  /// A rows × n dataset (1-D for n == 1), rows = any_rows: whatever it has.
  template <class T>
  Array<T> array(const std::string& name, std::size_t rows, std::size_t n) const {
    const std::string dataset = path(name);
    Array<T> a = file_.read<T>(dataset);
    const bool ok = n == 1 ? a.shape.size() == 1 : (a.shape.size() == 2 && a.shape[1] == n);
    const bool rows_ok = !a.shape.empty() && (rows == any_rows || a.shape[0] == rows);
    if (!ok || !rows_ok) {
      std::string found;
      for (std::size_t k = 0; k < a.shape.size(); ++k) found += (k ? "×" : "") + count(a.shape[k]);
      if (found.empty()) found = "scalar";
      throw InputError(file_.path() + ": dataset " + dataset + " has shape " + found +
                       ", expected " + (rows == any_rows ? "rows" : count(rows)) +
                       (n == 1 ? "" : "×" + count(n)));
    }
    return a;
  }

  template <class T>
  std::vector<T> column(const std::string& name, std::size_t rows) const {
    return array<T>(name, rows, 1).values;
  }

  template <class Vector>
  std::vector<Vector> vectors(const std::string& name, std::size_t rows) const {
    constexpr int n = Vector::SizeAtCompileTime;
    const Array<double> a = array<double>(name, rows, n);
    std::vector<Vector> out(a.rows());
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int k = 0; k < n; ++k) out[i][k] = a.values[i * n + k];
    return out;
  }

  template <int dim>
  Mat<dim> matrix(const std::string& name) const {
    const Array<double> a = array<double>(name, dim, dim);
    Mat<dim> m;
    for (int r = 0; r < dim; ++r)
      for (int c = 0; c < dim; ++c) m(r, c) = a.values[r * dim + c];
    return m;
  }

  /// Indices and flags: 0 ≤ value ≤ max.
  std::vector<int> indices(const std::string& name, std::size_t rows, long long max) const {
    std::vector<int> values = column<int>(name, rows);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (values[k] < 0 || values[k] > max)
        throw InputError(file_.path() + ": dataset " + path(name) + " has " +
                         std::to_string(values[k]) + " at row " + count(k) + ", expected 0 to " +
                         std::to_string(max));
    return values;
  }

  double scalar(const std::string& object_name, const std::string& attribute) const {
    return single(file_.read_double_attribute(object(object_name), attribute), object_name,
                  attribute);
  }
  long long integer(const std::string& object_name, const std::string& attribute) const {
    return single(file_.read_integer_attribute(object(object_name), attribute), object_name,
                  attribute);
  }
  bool flag(const std::string& object_name, const std::string& attribute) const {
    return single(file_.read_bool_attribute(object(object_name), attribute), object_name,
                  attribute);
  }
  template <int dim>
  Vec<dim> vector_attribute(const std::string& object_name, const std::string& attribute) const {
    const auto values = file_.read_double_attribute(object(object_name), attribute);
    require_length(values.size(), dim, object_name, attribute);
    Vec<dim> v;
    for (int k = 0; k < dim; ++k) v[k] = values[k];
    return v;
  }
  template <int dim>
  std::array<bool, dim> flags_attribute(const std::string& object_name,
                                        const std::string& attribute) const {
    const auto values = file_.read_bool_attribute(object(object_name), attribute);
    require_length(values.size(), dim, object_name, attribute);
    std::array<bool, dim> flags{};
    for (int k = 0; k < dim; ++k) flags[k] = values[k];
    return flags;
  }
  std::string text(const std::string& object_name, const std::string& attribute) const {
    return file_.read_string_attribute(object(object_name), attribute);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_.path() + ": " + what);
  }

 private:
  void require_length(std::size_t found, std::size_t expected, const std::string& object_name,
                      const std::string& attribute) const {
    if (found != expected)
      fail("attribute " + attribute + " of " + object(object_name) + " has " + count(found) +
           " values, expected " + count(expected));
  }
  template <class T>
  T single(const std::vector<T>& values, const std::string& object_name,
           const std::string& attribute) const {
    require_length(values.size(), 1, object_name, attribute);
    return values[0];
  }

  const H5File& file_;
  std::string group_;
};

template <int dim>
std::vector<ContactHistory<dim>> read_histories(const SnapshotReader& r, const std::string& group,
                                                std::size_t n) {
  const auto spring = r.vectors<Vec<dim>>(group + "/tangential_spring", n);
  const auto normal = r.vectors<Vec<dim>>(group + "/tangential_normal", n);
  const auto sliding = r.indices(group + "/sliding", n, 1);
  const auto moment = r.vectors<AngularVec<dim>>(group + "/rolling_moment", n);
  const auto rolling = r.indices(group + "/rolling", n, 1);
  std::vector<ContactHistory<dim>> histories(n);
  for (std::size_t k = 0; k < n; ++k) {
    histories[k].tangential.spring = spring[k];
    histories[k].tangential.normal = normal[k];
    histories[k].tangential.sliding = sliding[k] != 0;
    histories[k].rolling.moment = moment[k];
    histories[k].rolling.rolling = rolling[k] != 0;
  }
  return histories;
}

std::size_t to_size(const SnapshotReader& r, long long value, const std::string& what) {
  if (value < 0) r.fail(what + " is " + std::to_string(value) + ", expected ≥ 0");
  return static_cast<std::size_t>(value);
}

/// Where a snapshot's parts lie under its group: version 2 keeps the particles, the cell and
/// walls and the contact state in groups of their own; version 1 had the cell's attributes,
/// its velocity gradient and the contact state on the snapshot's group itself.
struct SnapshotLayout {
  std::string cell;     // the cell's attributes and velocity_gradient
  std::string walls;    // the walls' datasets
  std::string contact;  // the contact state's attributes and groups ("": the snapshot's)

  static SnapshotLayout version(long long v) {
    if (v == 1) return {"", "walls", ""};
    return {"cell", "cell/walls", "contact_state"};
  }
};

std::string within(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "/" + name;
}

template <int dim>
ParticleState<dim> read_particles(const SnapshotReader& r, const H5File& file) {
  ParticleState<dim> p;
  p.position = r.vectors<Vec<dim>>("particles/position", any_rows);
  const std::size_t n = p.position.size();
  p.velocity = r.vectors<Vec<dim>>("particles/velocity", n);
  p.force = r.vectors<Vec<dim>>("particles/force", n);
  p.angular_velocity = r.vectors<AngularVec<dim>>("particles/angular_velocity", n);
  p.torque = r.vectors<AngularVec<dim>>("particles/torque", n);
  p.radius = r.column<double>("particles/radius", n);
  p.mass = r.column<double>("particles/mass", n);
  p.inertia = r.column<double>("particles/inertia", n);
  p.material = r.column<int>("particles/material", n);
  if (file.exists(r.path("particles/clamp"))) p.clamp = r.column<int>("particles/clamp", n);
  if (file.exists(r.path("particles/rotation_held")))
    p.rotation_held = r.column<int>("particles/rotation_held", n);
  return p;
}

template <int dim>
void read_cell(const SnapshotReader& r, const SnapshotLayout& layout, CellState<dim>& s) {
  s.box.min = r.vector_attribute<dim>(layout.cell, "box_min");
  s.box.max = r.vector_attribute<dim>(layout.cell, "box_max");
  s.box.periodic = r.flags_attribute<dim>(layout.cell, "periodic");
  s.lees_edwards_offset = r.scalar(layout.cell, "lees_edwards_offset");
  s.velocity_gradient = r.matrix<dim>(within(layout.cell, "velocity_gradient"));
  const std::string& wg = layout.walls;
  const auto point = r.vectors<Vec<dim>>(within(wg, "point"), any_rows);
  const std::size_t w = point.size();
  const auto normal = r.vectors<Vec<dim>>(within(wg, "normal"), w);
  const auto velocity = r.vectors<Vec<dim>>(within(wg, "velocity"), w);
  const auto force = r.vectors<Vec<dim>>(within(wg, "force"), w);
  const auto material = r.column<int>(within(wg, "material"), w);
  const auto contacts = r.column<int>(within(wg, "contacts"), w);
  s.walls.resize(w);
  for (std::size_t k = 0; k < w; ++k) {
    auto& wall = s.walls[k];
    wall.name = r.text(wg, "name_" + count(k));
    wall.point = point[k];
    wall.normal = normal[k];
    wall.velocity = velocity[k];
    wall.force = force[k];
    wall.material = material[k];
    wall.contacts = contacts[k];
  }
}

/// MD's contact state under `g` (n particles).
template <int dim>
void read_md_contact_state(const SnapshotReader& r, const std::string& g, std::size_t n,
                           MdContactState<dim>& s) {
  const auto in = [&](const std::string& name) { return within(g, name); };
  s.wall_contact_force_sum = r.scalar(g, "wall_contact_force_sum");
  s.wall_contact_count = static_cast<int>(r.integer(g, "wall_contact_count"));
  s.stress_moment = r.matrix<dim>(in("stress_moment"));

  auto& nb = s.neighbours;
  const long long last = static_cast<long long>(n) - 1;  // the largest particle index
  const auto pi = r.indices(in("neighbours/i"), any_rows, last);
  const std::size_t np = pi.size();
  const auto pj = r.indices(in("neighbours/j"), np, last);
  const auto image = r.array<int>(in("neighbours/image"), np, dim).values;
  nb.pairs.resize(np);
  for (std::size_t k = 0; k < np; ++k) {
    nb.pairs[k].i = pi[k];
    nb.pairs[k].j = pj[k];
    for (int d = 0; d < dim; ++d) nb.pairs[k].image[d] = image[k * dim + d];
  }
  for (long long v : r.column<long long>(in("neighbours/row_begin"), any_rows))
    nb.row_begin.push_back(to_size(r, v, "a row start of " + r.path(in("neighbours/row_begin"))));
  nb.reference_positions = r.vectors<Vec<dim>>(in("neighbours/reference_position"), any_rows);
  const auto wrap = r.column<int>(in("neighbours/reference_wrap"), dim);
  for (int d = 0; d < dim; ++d) nb.reference_wrap[d] = wrap[d];
  const std::string ng = in("neighbours");
  nb.reference_box.min = r.vector_attribute<dim>(ng, "reference_box_min");
  nb.reference_box.max = r.vector_attribute<dim>(ng, "reference_box_max");
  nb.reference_box.periodic = r.flags_attribute<dim>(ng, "reference_periodic");
  nb.reference_offset = r.scalar(ng, "reference_offset");
  nb.built = r.flag(ng, "built");
  nb.candidate_checks =
      to_size(r, r.integer(ng, "candidate_checks"), "neighbours candidate_checks");
  nb.builds = to_size(r, r.integer(ng, "builds"), "neighbours builds");
  nb.levels = static_cast<int>(r.integer(ng, "levels"));

  s.history = read_histories<dim>(r, in("contact_history"), np);

  const auto sizes = r.column<long long>(in("wall_history/size"), any_rows);
  s.wall_history.resize(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k)
    s.wall_history[k].assign(to_size(r, sizes[k], "a size in " + r.path(in("wall_history/size"))),
                             ContactHistory<dim>());
  const auto wall_index = r.column<int>(in("wall_history/wall"), any_rows);
  const std::size_t entries = wall_index.size();
  const auto particle_index = r.column<int>(in("wall_history/particle"), entries);
  const auto histories = read_histories<dim>(r, in("wall_history"), entries);
  for (std::size_t e = 0; e < entries; ++e) {
    const int k = wall_index[e], i = particle_index[e];
    if (k < 0 || static_cast<std::size_t>(k) >= sizes.size() || i < 0 ||
        static_cast<std::size_t>(i) >= s.wall_history[k].size())
      r.fail("wall history entry " + count(e) + " is for wall " + std::to_string(k) +
             ", particle " + std::to_string(i) + ": outside the stored sizes");
    s.wall_history[k][i] = histories[e];
  }

  const auto ci = r.indices(in("contacts/i"), any_rows, last);
  const std::size_t c = ci.size();
  const auto cj = r.indices(in("contacts/j"), c, last);
  const auto cpoint = r.vectors<Vec<dim>>(in("contacts/point"), c);
  const auto cnormal = r.vectors<Vec<dim>>(in("contacts/normal"), c);
  const auto cbranch = r.vectors<Vec<dim>>(in("contacts/branch"), c);
  const auto cnormal_force = r.column<double>(in("contacts/normal_force"), c);
  const auto ctangential = r.vectors<Vec<dim>>(in("contacts/tangential_force"), c);
  const auto crolling = r.vectors<AngularVec<dim>>(in("contacts/rolling_moment"), c);
  s.contacts.resize(c);
  for (std::size_t k = 0; k < c; ++k) {
    auto& contact = s.contacts[k];
    contact.i = ci[k];
    contact.j = cj[k];
    contact.point = cpoint[k];
    contact.normal = cnormal[k];
    contact.branch = cbranch[k];
    contact.force.normal_force = cnormal_force[k];
    contact.force.tangential_force = ctangential[k];
    contact.force.rolling_moment = crolling[k];
  }

  const auto offsets = r.column<long long>(in("interactions/offsets"), any_rows);
  const auto values = r.column<double>(in("interactions/values"), any_rows);
  if (offsets.empty() || offsets.front() != 0 ||
      offsets.back() != static_cast<long long>(values.size()))
    r.fail(r.path(in("interactions/offsets")) + " does not start at 0 and end at the " +
           count(values.size()) + " values of " + r.path(in("interactions/values")));
  for (std::size_t k = 0; k + 1 < offsets.size(); ++k) {
    if (offsets[k + 1] < offsets[k])
      r.fail(r.path(in("interactions/offsets")) + " decreases at row " + count(k + 1));
    s.interaction_states.emplace_back(values.begin() + offsets[k], values.begin() + offsets[k + 1]);
  }
}

template <int dim>
MdSnapshot<dim> read_snapshot(const H5File& file, const std::string& g,
                              const SnapshotLayout& layout) {
  const SnapshotReader r(file, g);
  MdSnapshot<dim> s;
  s.time = r.scalar("", "time");
  s.steps = static_cast<long>(r.integer("", "steps"));
  s.friction_enabled = r.flag("", "friction_enabled");
  if (!layout.contact.empty()) {
    // Each method stores its own contact state: a CD checkpoint's is not MD's.
    const std::string method = r.text(layout.contact, "method");
    if (method != "md")
      r.fail(r.object(layout.contact) + " holds the contact state of method \"" + method +
             "\", expected that of md (a checkpoint of the md stage)");
  }
  s.particles = read_particles<dim>(r, file);
  read_cell<dim>(r, layout, s);
  read_md_contact_state<dim>(r, layout.contact, s.particles.size(), s);
  return s;
}

}  // namespace

template <int dim>
MdSnapshot<dim> read_md_snapshot(const H5File& file, const std::string& g) {
  // A group without a cell group is of the version 1 layout.
  const bool grouped = file.exists(join(g, "cell"));
  return read_snapshot<dim>(file, g, SnapshotLayout::version(grouped ? 2 : 1));
}

template <int dim>
void write_md_checkpoint(const std::string& path, const MdSnapshot<dim>& snapshot,
                         const MdProtocolState& protocol,
                         const std::vector<PhaseContactNetwork<dim>>& phases) {
  check_snapshot(snapshot);
  // The keys go into one string attribute, one per line (a dataset per key would cost a few
  // kB of HDF5 metadata each, and a protocol's strain series has thousands).
  std::string keys;
  std::vector<double> values;
  for (const auto& [key, value] : protocol.values) {
    if (key.empty() || key.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("md checkpoint " + path + ": protocol value key \"" + key +
                                  "\": expected a non-empty name without line breaks");
    keys += (values.empty() ? "" : "\n") + key;
    values.push_back(value);
  }
  H5File file = H5File::create(path);
  file.write_attribute("/", "format", checkpoint_format);
  file.write_attribute("/", "version", checkpoint_version);
  file.write_attribute("/", "dim", static_cast<long long>(dim));
  file.create_group("/protocol");
  file.write_attribute("/protocol", "protocol", protocol.protocol);
  file.write_attribute("/protocol", "phase", protocol.phase);
  file.write_attribute("/protocol", "scene", protocol.scene);
  file.write_attribute("/protocol", "value_keys", keys);
  file.write("/protocol/values", values, values.size(), 1, "");
  write_md_snapshot<dim>(file, snapshot, "");
  write_phase_contacts<dim>(file, phases, "/phases");
  file.commit();
}

template <int dim>
MdCheckpoint<dim> read_md_checkpoint(const std::string& path) {
  const std::string expected = std::string("expected an MD checkpoint (format \"") +
                               checkpoint_format + "\") of a " + std::to_string(dim) + "D run";
  H5File file = [&] {
    try {
      return H5File::open_read(path);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + "; " + expected +
                       " (a truncated or partial file cannot be read)");
    }
  }();
  if (!file.has_attribute("/", "format"))
    throw InputError(path + ": not an MD checkpoint (no attribute format on /); " + expected);
  const std::string format = file.read_string_attribute("/", "format");
  if (format != checkpoint_format)
    throw InputError(path + ": not an MD checkpoint (format \"" + format + "\"); " + expected);
  const SnapshotReader r(file, "");
  const long long version = r.integer("", "version");
  if (version < 1 || version > checkpoint_version)
    throw InputError(path + ": MD checkpoint version " + std::to_string(version) +
                     ", this build reads versions 1 to " + std::to_string(checkpoint_version));
  const long long file_dim = r.integer("", "dim");
  if (file_dim != dim)
    throw InputError(path + ": MD checkpoint of a " + std::to_string(file_dim) +
                     "D run, expected " + std::to_string(dim) + "D");
  MdCheckpoint<dim> checkpoint;
  checkpoint.protocol.protocol = r.text("protocol", "protocol");
  checkpoint.protocol.phase = r.text("protocol", "phase");
  checkpoint.protocol.scene = r.text("protocol", "scene");
  std::vector<std::string> keys;
  const std::string joined = r.text("protocol", "value_keys");
  for (std::size_t begin = 0; !joined.empty();) {
    const std::size_t end = std::min(joined.find('\n', begin), joined.size());
    keys.push_back(joined.substr(begin, end - begin));
    if (end == joined.size()) break;
    begin = end + 1;
  }
  const auto values = r.column<double>("protocol/values", keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) checkpoint.protocol.values[keys[k]] = values[k];
  if (checkpoint.protocol.values.size() != keys.size())
    r.fail("attribute value_keys of /protocol repeats a key");
  checkpoint.snapshot = read_snapshot<dim>(file, "", SnapshotLayout::version(version));
  checkpoint.phases = read_phase_contacts<dim>(file, "/phases", "md");
  return checkpoint;
}

#define FORCECHAIN_IO_INSTANTIATE(D)                                                     \
  template void write_md_checkpoint<D>(const std::string&, const MdSnapshot<D>&,         \
                                       const MdProtocolState&,                           \
                                       const std::vector<PhaseContactNetwork<D>>&);      \
  template MdCheckpoint<D> read_md_checkpoint<D>(const std::string&);                    \
  template void write_md_snapshot<D>(H5File&, const MdSnapshot<D>&, const std::string&); \
  template MdSnapshot<D> read_md_snapshot<D>(const H5File&, const std::string&);
FORCECHAIN_IO_INSTANTIATE(2)
FORCECHAIN_IO_INSTANTIATE(3)
#undef FORCECHAIN_IO_INSTANTIATE

}  // namespace forcechain::io
