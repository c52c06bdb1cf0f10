#include "io/md_series.h"

#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "core/errors.h"

namespace forcechain::io {

namespace {

template <int dim>
Packing<dim> packing_of(const ParticleState<dim>& particles, const Box<dim>& box) {
  Packing<dim> packing;
  packing.box = box;
  packing.center = particles.position;
  packing.radius = particles.radius;
  return packing;
}

/// "md/<stem>_NNNNN.vtp", relative to the run directory (as md.pvd names it, so that the run
/// directory can be moved).
std::string numbered(const char* stem, std::size_t index) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%05zu", index);
  return std::string("md/") + stem + "_" + digits + ".vtp";
}

}  // namespace

template <int dim>
void write_md_particles_vtp(const std::string& path, const ParticleState<dim>& particles,
                            const Box<dim>& box,
                            const std::map<std::string, std::vector<double>>& scalar_arrays) {
  static const std::set<std::string> reserved{
      "radius", "velocity", "angular_velocity", "force", "material", "id", "label"};
  for (const auto& entry : scalar_arrays)
    if (reserved.count(entry.first))
      throw std::invalid_argument(path + ": the particle array \"" + entry.first +
                                  "\" is written already; give extra arrays other names");
  std::map<std::string, std::vector<double>> scalars = scalar_arrays;
  scalars["material"].assign(particles.material.begin(), particles.material.end());
  std::map<std::string, std::vector<Vec<dim>>> vectors{{"velocity", particles.velocity},
                                                       {"force", particles.force}};
  if constexpr (dim == 2) {
    auto& omega = scalars["angular_velocity"];
    for (const auto& w : particles.angular_velocity) omega.push_back(w[0]);
  } else {
    vectors["angular_velocity"] = particles.angular_velocity;
  }
  write_particles_vtp<dim>(path, packing_of(particles, box), scalars, vectors);
}

template <int dim>
void write_md_contacts_vtp(const std::string& path, const ParticleState<dim>& particles,
                           const Box<dim>& box, const ContactNetwork<dim>& network) {
  write_contacts_vtp<dim>(path, packing_of(particles, box), network);
}

template <int dim>
MdSeriesWriter<dim>::MdSeriesWriter(std::string directory) : directory_(std::move(directory)) {
  std::error_code error;
  std::filesystem::create_directories(directory_ + "/md", error);
  require_input(!error && std::filesystem::is_directory(directory_ + "/md"),
                "cannot create the MD output directory " + directory_ + "/md" +
                    (error ? ": " + error.message() : std::string()));
}

template <int dim>
std::string MdSeriesWriter<dim>::particles_path(std::size_t index) const {
  return directory_ + "/" + numbered("particles", index);
}

template <int dim>
std::string MdSeriesWriter<dim>::contacts_path(std::size_t index) const {
  return directory_ + "/" + numbered("contacts", index);
}

template <int dim>
void MdSeriesWriter<dim>::write(double time, const ParticleState<dim>& particles,
                                const Box<dim>& box, const ContactNetwork<dim>& network,
                                const std::map<std::string, std::vector<double>>& scalar_arrays) {
  const std::size_t index = times_.size();
  write_md_particles_vtp<dim>(particles_path(index), particles, box, scalar_arrays);
  write_md_contacts_vtp<dim>(contacts_path(index), particles, box, network);
  std::vector<double> times = times_;
  times.push_back(time);
  std::vector<PvdEntry> entries;
  entries.reserve(2 * times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    entries.push_back({times[k], numbered("particles", k), 0});
    entries.push_back({times[k], numbered("contacts", k), 1});
  }
  write_pvd(pvd_path(), entries);
  times_ = std::move(times);
}

#define FORCECHAIN_IO_INSTANTIATE(D)                                                          \
  template void write_md_particles_vtp<D>(const std::string&, const ParticleState<D>&,        \
                                          const Box<D>&,                                      \
                                          const std::map<std::string, std::vector<double>>&); \
  template void write_md_contacts_vtp<D>(const std::string&, const ParticleState<D>&,         \
                                         const Box<D>&, const ContactNetwork<D>&);            \
  template class MdSeriesWriter<D>;
FORCECHAIN_IO_INSTANTIATE(2)
FORCECHAIN_IO_INSTANTIATE(3)
#undef FORCECHAIN_IO_INSTANTIATE

}  // namespace forcechain::io
