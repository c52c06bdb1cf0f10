#include "dem/md_sample.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.h"

namespace forcechain::dem {

namespace {

const char* wall_name(int dim, int index) {
  static const char* names2[] = {"left", "right", "bottom", "top"};
  static const char* names3[] = {"left", "right", "front", "back", "bottom", "top"};
  return dim == 2 ? names2[index] : names3[index];
}

}  // namespace

template <int dim>
std::vector<PlaneWall<dim>> box_walls(const Box<dim>& box, int wall_material) {
  std::vector<PlaneWall<dim>> walls;
  for (int d = 0; d < dim; ++d) {
    const Vec<dim> e = Vec<dim>::Unit(d);
    walls.push_back(make_wall<dim>(wall_name(dim, 2 * d), box.min, e, wall_material));
    walls.push_back(
        make_wall<dim>(wall_name(dim, 2 * d + 1), box.max, Vec<dim>(-e), wall_material));
  }
  return walls;
}

template <int dim>
GranularSample<dim>::GranularSample(GranularSystem<dim>& system, MdBoundary boundary)
    : system_(system), boundary_(boundary) {
  const auto& box = system_.box();
  if (boundary_ == MdBoundary::periodic) {
    for (int d = 0; d < dim; ++d)
      require_input(box.periodic[d], "md: a periodic cell needs every axis periodic; axis " +
                                         std::to_string(d) + " is not");
  } else {
    const auto& walls = system_.walls();
    require_input(walls.size() >= 2 * dim, "md: a wall box needs " + std::to_string(2 * dim) +
                                               " walls, the system has " +
                                               std::to_string(walls.size()));
    for (int d = 0; d < dim; ++d)
      for (int side = 0; side < 2; ++side) {
        const Vec<dim> expected = (side == 0 ? 1.0 : -1.0) * Vec<dim>::Unit(d);
        require_input((walls[2 * d + side].normal - expected).norm() < 1e-12,
                      "md: wall " + std::to_string(2 * d + side) + " (\"" +
                          walls[2 * d + side].name + "\") is not the box wall " +
                          wall_name(dim, 2 * d + side));
      }
  }
  const auto& p = system_.particles();
  double diameter = 0, mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    diameter += 2 * p.radius[i];
    mass += p.mass[i];
    particle_volume_ += ball_volume<dim>(p.radius[i]);
  }
  mean_diameter_ = diameter / p.size();
  mean_density_ = mass / particle_volume_;
}

template <int dim>
Vec<dim> GranularSample<dim>::extent() const {
  if (boundary_ == MdBoundary::periodic) return system_.box().extent();
  const auto& walls = system_.walls();
  Vec<dim> l;
  for (int d = 0; d < dim; ++d) l[d] = walls[2 * d + 1].point[d] - walls[2 * d].point[d];
  return l;
}

template <int dim>
double GranularSample<dim>::volume() const {
  return extent().prod();
}

template <int dim>
void GranularSample<dim>::set_strain_rates(const Vec<dim>& rates, double shear_rate) {
  require_input(rates.allFinite() && std::isfinite(shear_rate), "md: non-finite strain rate");
  require_input(shear_rate == 0 || (dim == 2 && boundary_ == MdBoundary::periodic),
                "md: simple shear (γ̇ = " + figure(shear_rate) +
                    " 1/s) needs a 2D periodic cell (Lees–Edwards)");
  rates_ = rates;
  shear_rate_ = shear_rate;
  if (boundary_ == MdBoundary::periodic) {
    Mat<dim> L = Mat<dim>::Zero();
    L.diagonal() = rates;
    L(0, 1) = shear_rate;
    system_.set_velocity_gradient(L);
  } else {
    auto& walls = system_.walls();
    const Vec<dim> l = extent();
    for (int d = 0; d < dim; ++d) {
      const double v = 0.5 * rates[d] * l[d];  // each wall moves outward at v
      walls[2 * d].velocity = -v * Vec<dim>::Unit(d);
      walls[2 * d + 1].velocity = v * Vec<dim>::Unit(d);
    }
  }
}

template <int dim>
double GranularSample<dim>::strain_rate_for(double inertial_number, double pressure) const {
  require_input(inertial_number > 0 && std::isfinite(inertial_number),
                "md: inertial number " + figure(inertial_number) + " must be positive");
  require_input(pressure > 0 && std::isfinite(pressure),
                "md: the pressure scale " + figure(pressure) + " Pa must be positive");
  return inertial_number / (mean_diameter_ * std::sqrt(mean_density_ / pressure));
}

template <int dim>
MdFigures<dim> GranularSample<dim>::figures(double pressure_scale) const {
  MdFigures<dim> f;
  f.volume = volume();
  f.solid_fraction = particle_volume_ / f.volume;
  f.stress = system_.stress_moment() / f.volume;
  f.pressure = -f.stress.trace() / dim;
  for (int d = 0; d < dim; ++d) f.axial_pressure[d] = -f.stress(d, d);
  // Intact cohesive bonds are (cemented) contacts; capillary bridges are not, the contacts
  // they wet are counted as contacts already.
  const std::size_t contacts = system_.contacts().size() + system_.bonded_contacts();
  f.coordination = 2.0 * contacts / system_.particles().size();
  const double p = f.pressure > 0 ? f.pressure : pressure_scale;
  const double rate = std::max(rates_.cwiseAbs().maxCoeff(), std::abs(shear_rate_));
  f.inertial_number = p > 0 ? rate * mean_diameter_ * std::sqrt(mean_density_ / p) : 0;
  f.p_over_kn = system_.pressure_over_stiffness(f.pressure, mean_diameter_);
  f.kinetic_energy = system_.kinetic_energy();
  f.kinetic_energy_ratio = pressure_scale > 0
                               ? f.kinetic_energy / (pressure_scale * particle_volume_)
                               : f.kinetic_energy;
  f.unbalanced_force_ratio = system_.unbalanced_force_ratio();
  f.steps = system_.steps();
  f.time = system_.time();
  return f;
}

template <int dim>
void GranularSample<dim>::damp(double rate) {
  if (rate <= 0) return;
  const double factor = std::exp(-rate * system_.time_step());
  auto& p = system_.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] *= factor;
    p.angular_velocity[i] *= factor;
  }
}

double StressServo::strain_rate(double axial_pressure, double axial_stiffness, double& integral,
                                double interval) const {
  const double resistance = axial_stiffness * time_constant;
  const double error = target - axial_pressure;
  if (!(resistance > 0)) return error > 0 ? -max_rate : (error < 0 ? max_rate : 0.0);
  const double integral_term = integral_time > 0 ? integral / integral_time : 0.0;
  const double rate = (error + integral_term) / resistance;
  if (std::abs(rate) < max_rate) {
    if (integral_time > 0) integral += error * interval;
    return -rate;
  }
  return rate > 0 ? -max_rate : max_rate;
}

template <int dim>
Vec<dim> axial_stiffness(const GranularSample<dim>& sample) {
  return sample.system().servo_stiffness_sum() / sample.volume();
}

template Vec<2> axial_stiffness<2>(const GranularSample<2>&);
template Vec<3> axial_stiffness<3>(const GranularSample<3>&);
template <int dim>
KineticEnergyConcentration kinetic_energy_concentration(const GranularSystem<dim>& system,
                                                        int count) {
  const auto& s = system.particles();
  const std::size_t n = s.size();
  std::vector<double> energy(n);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    energy[i] = 0.5 * (s.mass[i] * s.velocity[i].squaredNorm() +
                       s.inertia[i] * s.angular_velocity[i].squaredNorm());
    total += energy[i];
  }
  std::vector<int> contacts(n, 0);
  for (const auto& c : system.contacts()) {
    ++contacts[std::size_t(c.i)];
    ++contacts[std::size_t(c.j)];
  }
  KineticEnergyConcentration out;
  out.particles = static_cast<int>(std::min<std::size_t>(std::size_t(std::max(count, 0)), n));
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::partial_sort(order.begin(), order.begin() + out.particles, order.end(),
                    [&](std::size_t a, std::size_t b) { return energy[a] > energy[b]; });
  double top = 0;
  for (int k = 0; k < out.particles; ++k) {
    top += energy[order[std::size_t(k)]];
    out.underconstrained += contacts[order[std::size_t(k)]] < dim + 1;
  }
  out.share = total > 0 ? top / total : 0;
  return out;
}

template KineticEnergyConcentration kinetic_energy_concentration<2>(const GranularSystem<2>&, int);
template KineticEnergyConcentration kinetic_energy_concentration<3>(const GranularSystem<3>&, int);
template std::vector<PlaneWall<2>> box_walls<2>(const Box<2>&, int);
template std::vector<PlaneWall<3>> box_walls<3>(const Box<3>&, int);
template class GranularSample<2>;
template class GranularSample<3>;

}  // namespace forcechain::dem
