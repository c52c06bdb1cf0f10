#include "app/analysis_stage.h"

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "analysis/coordination.h"
#include "analysis/distributions.h"
#include "analysis/fabric.h"
#include "analysis/fits.h"
#include "analysis/force_figures.h"
#include "analysis/network_comparison.h"
#include "analysis/particle_stress.h"
#include "analysis/pressure_phases.h"
#include "app/parameters.h"

namespace forcechain::app {

namespace an = forcechain::analysis;
using dealii::Patterns::Anything;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;

template <int dim>
void AnalysisStage<dim>::declare_parameters(dealii::ParameterHandler& prm) {
  prm.enter_subsection("Analysis");
  prm.declare_entry("Networks", "", Anything(),
                    "Contact networks to analyse (lem, md, cd); empty: every network of the run.");
  prm.declare_entry("Bins", "40", Integer(4, 10000), "Bins of each PDF (linear and logarithmic).");
  prm.declare_entry("Tail threshold", "1", Double(0),
                    "f/⟨f⟩ above which the exponential tail is fitted (physics.md §7); the power "
                    "law is fitted below 1.");
  prm.declare_entry("Force reference", "0", Double(0),
                    "Normal forces are normalised by this force [N] (e.g. the largest capillary "
                    "force f_0 of a wet packing); 0: by the mean of each sample ⟨f⟩.");
  prm.declare_entry("Active threshold", "1e-9", Double(0),
                    "Contacts with |f_n| below this fraction of ⟨|f_n|⟩ are inactive (rattlers, "
                    "coordination, pressure phases).");
  prm.declare_entry("Stress component", dim == 2 ? "yy" : "zz",
                    dealii::Patterns::Selection(dim == 2 ? "xx|xy|yy" : "xx|xy|xz|yy|yz|zz"),
                    "Node-stress component whose PDF is computed per phase (default: the "
                    "vertical one, yy in 2D, zz in 3D).");
  prm.declare_entry("Particle network", "", Anything(),
                    "Network whose forces give the particle stresses and pressure phases; empty: "
                    "lem, else md, else cd.");
  prm.declare_entry("Fabric contacts", "active", dealii::Patterns::Selection("active|backbone"),
                    "Contacts of the fabric and force anisotropies: active (|f_n| above the "
                    "active threshold) or backbone (active, between two particles that are not "
                    "rattlers). A sheared frictional packing may have an empty backbone by the "
                    "rattler rule of fewer than dim+1 contacts, and particles held by walls or "
                    "the lattice boundary count as rattlers: active is the default.");
  prm.declare_entry(
      "Compare", "", Anything(),
      "Pairs of networks to compare, 'a:b, c:d' (contacts matched by particle pair).");
  prm.leave_subsection();
}

template <int dim>
AnalysisStage<dim>::AnalysisStage(dealii::ParameterHandler& prm, const std::string&) {
  prm.enter_subsection("Analysis");
  networks_ = split_list(prm.get("Networks"));
  bins_ = prm.get_integer("Bins");
  tail_threshold_ = prm.get_double("Tail threshold");
  force_reference_ = prm.get_double("Force reference");
  active_threshold_ = prm.get_double("Active threshold");
  stress_component_ = prm.get("Stress component");
  particle_network_ = prm.get("Particle network");
  fabric_contacts_ = prm.get("Fabric contacts");
  const std::string compare = prm.get("Compare");
  prm.leave_subsection();
  stress_i_ = stress_component_[0] - 'x';
  stress_j_ = stress_component_[1] - 'x';
  comparisons_ = parse_network_pairs(compare, entry_name("analysis", "Compare"));
}

std::vector<std::pair<std::string, std::string>> parse_network_pairs(const std::string& text,
                                                                     const std::string& where) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& item : split_list(text)) {
    const auto pair = split_list(item, ':');
    require_entry(pair.size() == 2 && pair[0] != pair[1], where, item,
                  "two different network names as a:b");
    pairs.emplace_back(pair[0], pair[1]);
  }
  return pairs;
}

namespace {

// One fit of physics.md §7: its figures when it describes the sample, else why not
// (an exception of the fit, or analysis::check_fit: a parameter out of its physical range,
// too few values for its parameters). A failed fit reports no parameters.
struct FitRecord {
  std::string name;  // the fit's method, e.g. "exponential_tail_mle"
  bool failed = false;
  std::string reason;
  std::vector<std::pair<std::string, double>> figures;
};

// A PDF (linear and logarithmic bins) and the CDF of one sample, for results.h5 and the
// report; the sample is normalised by `reference` (its mean unless given).
struct Distribution {
  std::string name;
  double reference = 0;
  an::Histogram linear, logarithmic;
  an::Cdf cumulative;
  std::vector<std::pair<std::string, double>> figures;  // summary + HDF5 attributes
  std::vector<FitRecord> fits;
};

// A sample with a distribution to describe: two values at least, not all equal (a sample of one
// value, e.g. the two equal particles of a single contact, has no range to bin).
bool has_spread(const std::vector<double>& values) {
  if (values.size() < 2) return false;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return *lo < *hi;
}

Distribution describe(const std::string& name, const std::vector<double>& values, std::size_t bins,
                      std::optional<double> reference = std::nullopt) {
  Distribution d;
  d.name = name;
  const auto normalised =
      reference ? an::normalise_by(values, *reference) : an::normalise_by_mean(values);
  d.reference = normalised.reference;
  d.linear = an::pdf(normalised.values, {bins, false, std::nullopt, std::nullopt});
  d.cumulative = an::cdf(normalised.values);
  const double smallest = *std::min_element(normalised.values.begin(), normalised.values.end());
  if (smallest > 0)
    d.logarithmic = an::pdf(normalised.values, {bins, true, std::nullopt, std::nullopt});
  d.figures = {{"reference", d.reference},
               {"samples", double(values.size())},
               {"pdf_integral", d.linear.integral},
               {"peak", an::pdf_peak_position(d.linear)},
               {"fraction_below_mean", an::fraction_below_mean(normalised.values)}};
  return d;
}

// The figures of a fit: each parameter with its uncertainty, the range, the counts, χ²/dof.
std::vector<std::pair<std::string, double>> fit_figures(const an::FitResult& fit) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, value] : fit.parameters) {
    out.emplace_back(name, value);
    out.emplace_back(name + "_uncertainty", fit.error(name));
  }
  out.emplace_back("range_min", fit.range_min);
  out.emplace_back("range_max", fit.range_max);
  out.emplace_back("samples", double(fit.samples));
  if (fit.bins > 0) out.emplace_back("bins", double(fit.bins));
  if (std::isfinite(fit.chi2_per_dof)) out.emplace_back("chi2_per_dof", fit.chi2_per_dof);
  return out;
}

// Fits of physics.md §7 on a compressive sample normalised by its mean. Every fit is recorded:
// a fit that cannot be made (too few values in its range) or that check_fit rejects is
// recorded as failed with the reason, not dropped and not reported as if valid.
std::vector<FitRecord> fit_forces(const std::vector<double>& f, double threshold) {
  std::vector<FitRecord> out;
  auto attempt = [&](const std::string& name, auto&& fit) {
    FitRecord record;
    record.name = name;
    try {
      const auto [result, extra] = fit();
      const an::FitValidity validity = an::check_fit(result);
      record.failed = !validity.valid;
      record.reason = validity.reason;
      if (validity.valid) {
        record.figures = fit_figures(result);
        record.figures.insert(record.figures.end(), extra.begin(), extra.end());
      }
    } catch (const std::exception& e) {
      record.failed = true;
      record.reason = e.what();
    }
    out.push_back(std::move(record));
  };
  using Extra = std::vector<std::pair<std::string, double>>;
  attempt("exponential_tail_mle", [&] {
    return std::pair{an::fit_exponential_tail_mle(f, threshold), Extra{}};
  });
  attempt("exponential_tail_lsq", [&] {
    return std::pair{an::fit_exponential_tail_lsq(f, threshold), Extra{}};
  });
  attempt("power_law_mle", [&] { return std::pair{an::fit_power_law_mle(f), Extra{}}; });
  attempt("power_law_lsq", [&] { return std::pair{an::fit_power_law_lsq(f), Extra{}}; });
  attempt("two_part_mle", [&] {
    const auto two = an::fit_two_part_mle(f);
    return std::pair{two.fit, Extra{{"relation_mismatch", two.relation_mismatch},
                                    {"relation_uncertainty", two.relation_uncertainty},
                                    {"relation_holds", two.relation_holds ? 1.0 : 0.0},
                                    {"correlation_alpha_beta", two.correlation_alpha_beta}}};
  });
  attempt("alternative_form_nlls", [&] { return std::pair{an::fit_alternative_form(f), Extra{}}; });
  return out;
}

void record(const Distribution& d, const std::string& key, Summary& summary) {
  for (const auto& [name, value] : d.figures) summary.set(key + "." + name, value);
  for (const auto& fit : d.fits) {
    const std::string k = key + "." + fit.name;
    summary.set(k + ".failed", fit.failed);
    if (fit.failed) summary.set(k + ".reason", fit.reason);
    for (const auto& [name, value] : fit.figures)
      if (name == "relation_holds")
        summary.set(k + "." + name, value != 0);
      else
        summary.set(k + "." + name, value);
  }
}

void write(io::H5File& file, const Distribution& d, const std::string& group) {
  auto histogram = [&](const an::Histogram& h, const std::string& sub) {
    if (h.edges.empty()) return;
    file.write(group + "/" + sub + "/edges", h.edges, h.edges.size(), 1, "1");
    file.write(group + "/" + sub + "/density", h.density, h.density.size(), 1, "1");
  };
  histogram(d.linear, "pdf_linear");
  histogram(d.logarithmic, "pdf_log");
  file.write(group + "/cdf/value", d.cumulative.values, d.cumulative.values.size(), 1, "1");
  file.write(group + "/cdf/probability", d.cumulative.probability, d.cumulative.probability.size(),
             1, "1");
  for (const auto& [name, value] : d.figures) file.write_attribute(group, name, value);
  // Fits as attributes of <group>/fits/<fit>: failed, and reason or the parameters (in units
  // of the mean force, like the sample they were fitted to).
  for (const auto& fit : d.fits) {
    const std::string g = group + "/fits/" + fit.name;
    file.create_group(g);
    file.write_attribute(g, "failed", fit.failed);
    if (fit.failed) file.write_attribute(g, "reason", fit.reason);
    for (const auto& [name, value] : fit.figures) file.write_attribute(g, name, value);
  }
}

}  // namespace

template <int dim>
void AnalysisStage<dim>::analyse_network(RunContext<dim>& ctx, const ContactNetwork<dim>& network,
                                         const std::string& key,
                                         std::optional<double> volume) const {
  auto& s = ctx.summary;
  s.set(key + ".contacts", network.size());
  if (network.size() < 2) {
    s.set(key + ".note", std::string("fewer than two contacts: no distributions"));
    return;
  }
  std::vector<Distribution> out;
  // Inactive contacts (|f_n| below the threshold, physics.md §1) carry no force: left out of the
  // distributions, whose low end they would otherwise stretch over many decades.
  const auto active = an::active_contacts(network, {active_threshold_});
  std::vector<double> normal;
  for (std::size_t c = 0; c < network.size(); ++c)
    if (active[c]) normal.push_back(network.normal_force[c]);
  s.set(key + ".active_contacts", normal.size());
  if (normal.size() < 2) return;
  const auto split = an::split_by_sign(normal);
  s.set(key + ".normal_force.fraction_tensile", an::fraction_tensile(normal));
  const auto reference =
      force_reference_ > 0 ? std::optional<double>(force_reference_) : std::nullopt;
  if (has_spread(split.compressive)) {
    Distribution d = describe("normal_force", split.compressive, bins_, reference);
    // The fits of physics.md §7 are in units of the mean force whatever the plotted reference.
    d.fits = fit_forces(an::normalise_by_mean(split.compressive).values, tail_threshold_);
    record(d, key + ".normal_force", s);
    out.push_back(std::move(d));
  }
  if (has_spread(split.tensile)) {
    Distribution d = describe("tensile_force", split.tensile, bins_, reference);
    record(d, key + ".tensile_force", s);
    out.push_back(std::move(d));
  }
  std::vector<double> ft;
  const auto all_ft = an::tangential_force_magnitudes(network);
  for (std::size_t c = 0; c < network.size(); ++c)
    if (active[c]) ft.push_back(all_ft[c]);
  if (std::count_if(ft.begin(), ft.end(), [](double v) { return v > 0; }) >= 2 && has_spread(ft)) {
    Distribution d = describe("tangential_force", ft, bins_);
    record(d, key + ".tangential_force", s);
    out.push_back(std::move(d));
  }
  std::optional<an::Coordination> z;
  if (ctx.packing) {
    z = an::coordination(*ctx.packing, network, {active_threshold_});
    s.set(key + ".coordination.z_all", z->z_all);
    s.set(key + ".coordination.z_backbone", z->z_backbone);
    s.set(key + ".coordination.rattler_fraction", z->rattler_fraction);
    s.set(key + ".coordination.rattlers", z->rattlers);
    s.set(key + ".coordination.z_compressive", z->z_compressive);
    s.set(key + ".coordination.z_tensile", z->z_tensile);
    s.set(key + ".coordination.z_backbone_compressive", z->z_backbone_compressive);
    s.set(key + ".coordination.z_backbone_tensile", z->z_backbone_tensile);
  }
  // results.h5 mirrors the summary: analysis.md.phases.2 → /analysis/md/phases/2.
  std::string group = "/" + key;
  std::replace(group.begin(), group.end(), '.', '/');
  ctx.results_writers.push_back([out, group](io::H5File& file) {
    for (const auto& d : out) write(file, d, group + "/" + d.name);
  });
  analyse_fabric(ctx, network, active, z ? &z->rattler : nullptr, key, group, volume);
}

template <int dim>
void AnalysisStage<dim>::analyse_fabric(RunContext<dim>& ctx, const ContactNetwork<dim>& network,
                                        const std::vector<bool>& active,
                                        const std::vector<bool>* rattler, const std::string& key,
                                        const std::string& group,
                                        std::optional<double> volume) const {
  auto& s = ctx.summary;
  const std::string k = key + ".fabric";
  // Which contacts: the active ones, and with "backbone" only those between two particles of
  // the backbone (rattlers removed, analysis/coordination).
  std::vector<bool> counted = active;
  const bool backbone = fabric_contacts_ == "backbone" && rattler;
  if (backbone)
    for (std::size_t c = 0; c < network.size(); ++c)
      counted[c] =
          counted[c] && !(*rattler)[network.pairs[c][0]] && !(*rattler)[network.pairs[c][1]];
  s.set(k + ".counted", std::string(backbone ? "backbone" : "active"));
  // V of the Love–Weber stress (q/p does not depend on it): the lattice box for the LEM (2D:
  // × its thickness, its forces being total forces), else the packing's box.
  if (!volume) {
    if (network.method == "lem" && ctx.lattice)
      volume = ctx.lattice->box.volume() * (dim == 2 ? ctx.lattice->thickness : 1.0);
    else if (ctx.packing)
      volume = ctx.packing->box.volume();
    else
      volume = 1.0;
  }
  an::Fabric<dim> f;
  an::FabricRose<dim> rose;
  try {
    f = an::fabric<dim>(network, counted, *volume);
    // 10° bins: over [0, 180°) in 2D, [0, 90°] from the major stress axis in 3D.
    rose = an::fabric_rose<dim>(network, counted, f, dim == 2 ? 18 : 9);
  } catch (const std::exception& e) {  // e.g. a network with a tensile mean force
    s.set(k + ".failed", true);
    s.set(k + ".reason", std::string(e.what()));
    return;
  }
  auto vector = [](const Vec<dim>& v) { return std::vector<double>(v.data(), v.data() + dim); };
  s.set(k + ".failed", false);
  s.set(k + ".contacts", f.contacts);
  s.set(k + ".mean_normal_force", f.mean_normal_force);
  s.set(k + ".reference_force", f.model.reference_force);
  s.set(k + ".a_c", f.contact.magnitude);
  s.set(k + ".a_n", f.normal_force.magnitude);
  s.set(k + ".a_t", f.tangential_force.magnitude);
  s.set(k + ".direction_c", vector(f.contact.direction));
  s.set(k + ".direction_n", vector(f.normal_force.direction));
  s.set(k + ".direction_t", vector(f.tangential_force.direction));
  s.set(k + ".direction_stress", vector(f.stress_deviator.direction));
  s.set(k + ".pressure", f.stress.trace() / dim);
  s.set(k + ".stress_ratio", f.stress_ratio);
  s.set(k + ".stress_ratio_estimate", f.stress_ratio_estimate);
  s.set(k + ".stress_ratio_estimate_tensor", f.stress_ratio_estimate_tensor);
  s.set(k + ".relative_difference", f.relative_difference);
  ctx.results_writers.push_back([f, rose, g = group + "/fabric", backbone](io::H5File& file) {
    auto tensor = [&](const std::string& name, const Mat<dim>& m, const char* units) {
      std::vector<double> rows;  // row-major
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j) rows.push_back(m(i, j));
      file.write(g + "/" + name, rows, std::vector<std::size_t>{dim, dim}, units);
    };
    tensor("fabric_tensor", f.fabric_tensor, "1");
    tensor("normal_force_tensor", f.normal_force_tensor, "1");
    tensor("tangential_force_tensor", f.tangential_force_tensor, "1");
    tensor("contact_anisotropy", f.model.contact, "1");
    tensor("normal_force_anisotropy", f.model.normal_force, "1");
    tensor("tangential_force_anisotropy", f.model.tangential_force, "1");
    tensor("stress", f.stress, "Pa");
    const char* density_units = dim == 2 ? "1/rad" : "1/sr";
    std::vector<long long> counts(rose.counts.begin(), rose.counts.end());
    auto series = [&](const std::string& name, const std::vector<double>& v, const char* units) {
      file.write(g + "/rose/" + name, v, v.size(), 1, units);
    };
    series("edges", rose.edges, "rad");
    file.write(g + "/rose/counts", counts, counts.size(), 1, "1");
    series("contact_density", rose.contact_density, density_units);
    series("mean_normal_force", rose.mean_normal_force, "N");
    series("mean_tangential_force", rose.mean_tangential_force, "N");
    series("model_angle", rose.model_angle, "rad");
    series("model_contact_density", rose.model_contact_density, density_units);
    series("model_mean_normal_force", rose.model_mean_normal_force, "N");
    series("model_mean_tangential_force", rose.model_mean_tangential_force, "N");
    file.write_attribute(g + "/rose", "axis",
                         std::vector<double>(rose.axis.data(), rose.axis.data() + dim));
    file.write_attribute(g, "counted", backbone ? "backbone" : "active");
    file.write_attribute(g, "contacts", (long long)f.contacts);
    file.write_attribute(g, "volume", f.volume);
    file.write_attribute(g, "mean_normal_force", f.mean_normal_force);
    file.write_attribute(g, "reference_force", f.model.reference_force);
    file.write_attribute(g, "a_c", f.contact.magnitude);
    file.write_attribute(g, "a_n", f.normal_force.magnitude);
    file.write_attribute(g, "a_t", f.tangential_force.magnitude);
    file.write_attribute(g, "stress_ratio", f.stress_ratio);
    file.write_attribute(g, "stress_ratio_estimate", f.stress_ratio_estimate);
    file.write_attribute(g, "relative_difference", f.relative_difference);
  });
}

template <int dim>
void AnalysisStage<dim>::analyse_particles(RunContext<dim>& ctx, const std::string& method) const {
  const auto& packing = *ctx.packing;
  const auto& network = ctx.contacts.at(method);
  an::ParticleStressOptions options;
  if (dim == 2 && ctx.lattice) options.thickness = ctx.lattice->thickness;
  const auto stresses = an::particle_stresses(packing, network, options);
  auto& s = ctx.summary;
  s.set("analysis.particles.network", method);
  s.set("analysis.particles.solid_fraction", stresses.solid_fraction);
  // Σ (V_i/V) σ_i against the macroscopic stress of the run (physics.md §6). For the LEM the
  // domain is the lattice box, and particles cut by it count whole: the difference says how much.
  if (method == "lem" && ctx.lem && ctx.lattice) {
    const double volume = ctx.lattice->box.volume() * (dim == 2 ? ctx.lattice->thickness : 1.0);
    const auto c =
        an::compare_with_macroscopic_stress(packing, stresses, ctx.lem->mean_stress, {}, volume);
    s.set("analysis.particles.stress_relative_difference", c.relative_difference);
    // The loading axis's component: σ_yy in 2D, σ_zz in 3D (as lem.boundary_stress_*).
    const std::string axis = dim == 2 ? "yy" : "zz";
    s.set("analysis.particles.volume_weighted_stress_" + axis, c.volume_weighted(dim - 1, dim - 1));
    s.set("analysis.particles.macroscopic_stress_" + axis, c.macroscopic(dim - 1, dim - 1));
  }
  std::vector<double> loaded;
  for (std::size_t i = 0; i < packing.size(); ++i)
    if (stresses.contacts[i] > 0) loaded.push_back(stresses.pressure[i]);
  std::vector<Distribution> out;
  if (has_spread(loaded)) {
    Distribution d = describe("pressure_distribution", loaded, bins_);
    d.figures.emplace_back("fraction_negative", an::fraction_tensile(loaded));
    record(d, "analysis.particles.pressure", s);
    out.push_back(std::move(d));
  }
  const auto phases = an::pressure_phases(packing, network, stresses.pressure,
                                          {active_threshold_, 1e-9, std::nullopt});
  const char* axes = "xyz";
  auto phase = [&](const an::PhaseClusters<dim>& p, const std::string& name) {
    const std::string key = "analysis.particles.pressure_phases." + name;
    bool any = false;
    std::vector<std::string> along;
    for (int a = 0; a < dim; ++a)
      if (p.largest_percolates[a]) {
        any = true;
        along.push_back(std::string(1, axes[a]));
      }
    s.set(key + ".particles", p.particles);
    s.set(key + ".clusters", p.sizes.size());
    s.set(key + ".largest_fraction", p.largest_fraction);
    s.set(key + ".percolates", any);
    s.set(key + ".percolates_along", along);
  };
  phase(phases.positive, "positive");
  phase(phases.negative, "negative");
  s.set("analysis.particles.pressure_phases.interface_fraction", phases.interface_fraction);

  std::vector<double> pressure = stresses.pressure;
  std::vector<int> positive = phases.positive.cluster, negative = phases.negative.cluster;
  auto sizes = [](const an::PhaseClusters<dim>& p) {
    return std::vector<long long>(p.sizes.begin(), p.sizes.end());
  };
  ctx.results_writers.push_back([out, pressure, positive, negative, pos = sizes(phases.positive),
                                 neg = sizes(phases.negative)](io::H5File& file) {
    file.write("/analysis/particles/pressure", pressure, pressure.size(), 1, "Pa");
    file.write("/analysis/particles/positive_cluster", positive, positive.size(), 1, "1");
    file.write("/analysis/particles/negative_cluster", negative, negative.size(), 1, "1");
    // Cluster size distributions (particles per cluster, largest first).
    file.write("/analysis/particles/positive_cluster_sizes", pos, pos.size(), 1, "1");
    file.write("/analysis/particles/negative_cluster_sizes", neg, neg.size(), 1, "1");
    for (const auto& d : out) write(file, d, "/analysis/particles/" + d.name);
  });
}

template <int dim>
void AnalysisStage<dim>::analyse_node_stress(RunContext<dim>& ctx) const {
  const auto& lattice = *ctx.lattice;
  const auto component = an::tensor_component<dim>(ctx.lem->node_stress, stress_i_, stress_j_);
  std::vector<Distribution> out;
  const std::vector<std::pair<std::string, int>> phases{
      {"all", -1}, {"particle", 1}, {"matrix", 2}};
  for (const auto& [name, code] : phases) {
    std::vector<double> values;
    for (std::size_t a = 0; a < lattice.nodes(); ++a)
      if (code < 0 || int(lattice.node_phase[a]) == code) values.push_back(component[a]);
    const std::string key = "analysis.node_stress." + name + "." + stress_component_;
    if (!has_spread(values)) continue;
    try {
      Distribution d = describe(name, values, bins_);
      d.figures.emplace_back("fraction_tensile",
                             an::fraction_tensile(values, an::SignConvention::tension_positive));
      record(d, key, ctx.summary);
      out.push_back(std::move(d));
    } catch (const InputError&
                 e) {  // a phase whose stresses cancel on average has no mean to normalise by
      ctx.summary.set(key + ".note", std::string(e.what()));
    }
  }
  const std::string group = "/analysis/node_stress_" + stress_component_;
  ctx.results_writers.push_back([out, group](io::H5File& file) {
    for (const auto& d : out) write(file, d, group + "/" + d.name);
  });
}

template <int dim>
void compare_run_networks(RunContext<dim>& ctx, const std::string& first, const std::string& second,
                          const std::string& key_prefix, const std::string& group_prefix,
                          const std::string& where) {
  const std::string key = key_prefix + "." + first + "_" + second;
  const auto a = ctx.contacts.find(first), b = ctx.contacts.find(second);
  require_input(a != ctx.contacts.end() && b != ctx.contacts.end(),
                where + " = " + first + ":" + second + ": this run has no network " +
                    (a == ctx.contacts.end() ? first : second));
  const auto c = an::compare_networks(a->second, b->second);
  auto& s = ctx.summary;
  s.set(key + ".matched", c.matched);
  s.set(key + ".unmatched_" + first, c.unmatched_first);
  s.set(key + ".unmatched_" + second, c.unmatched_second);
  s.set(key + ".normal_force_correlation", c.normal_force_correlation);
  s.set(key + ".tangential_force_correlation", c.tangential_force_correlation);
  std::vector<double> fa, fb;
  for (const auto& m : c.matches) {
    fa.push_back(a->second.normal_force[m.first]);
    fb.push_back(b->second.normal_force[m.second]);
  }
  const std::string group = group_prefix + "/" + first + "_" + second;
  ctx.results_writers.push_back([fa, fb, group, first, second](io::H5File& file) {
    file.write(group + "/" + first + "_normal_force", fa, fa.size(), 1, "N");
    file.write(group + "/" + second + "_normal_force", fb, fb.size(), 1, "N");
  });
}

template <int dim>
void AnalysisStage<dim>::run(RunContext<dim>& ctx) const {
  ScopedTimer timer(ctx.timings, "analysis");
  for (const auto& name : networks_)
    require_input(ctx.contacts.count(name) > 0, entry_name("analysis", "Networks") + " names " +
                                                    name +
                                                    ", which no earlier stage of this run made");
  const auto wanted = [&](const std::string& method) {
    return networks_.empty() ||
           std::find(networks_.begin(), networks_.end(), method) != networks_.end();
  };
  for (const auto& [method, network] : ctx.contacts)
    if (wanted(method)) analyse_network(ctx, network, "analysis." + method);
  // The states on the way (md: the end of every protocol phase), each analysed as the final one.
  for (const auto& [method, phases] : ctx.contact_phases)
    if (wanted(method))
      for (std::size_t k = 0; k < phases.size(); ++k)
        analyse_network(ctx, phases[k].network,
                        "analysis." + method + ".phases." + std::to_string(k));

  std::string method = particle_network_;
  if (method.empty())
    for (const char* m : {"lem", "md", "cd"})
      if (method.empty() && ctx.contacts.count(m)) method = m;
  if (!method.empty() && ctx.packing && ctx.contacts.count(method) &&
      ctx.contacts.at(method).size() > 0)
    analyse_particles(ctx, method);
  if (ctx.lem && ctx.lattice) analyse_node_stress(ctx);
  for (const auto& [first, second] : comparisons_)
    compare_run_networks(ctx, first, second, "analysis.compare", "/analysis/compare",
                         entry_name("analysis", "Compare"));
  ctx.reporter.message("analysis", "analysed " + std::to_string(ctx.contacts.size()) + " networks");
}

template class AnalysisStage<2>;
template class AnalysisStage<3>;
template void compare_run_networks<2>(RunContext<2>&, const std::string&, const std::string&,
                                      const std::string&, const std::string&, const std::string&);
template void compare_run_networks<3>(RunContext<3>&, const std::string&, const std::string&,
                                      const std::string&, const std::string&, const std::string&);

}  // namespace forcechain::app
