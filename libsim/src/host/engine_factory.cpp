// Backend selection and the constants derived once from a scene.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../engine/factory.h"
#include "../engine/inflow.h"
#include "sekiryu/sim/engine.h"
#include "porewater/pore_pressure.h"

namespace sekiryu {

Device parse_device(const std::string& s) {
  if (s == "cpu") return Device::cpu;
  if (s == "cuda") return Device::cuda;
  if (s == "auto") return Device::automatic;
  throw InputError("--device: unknown value '" + s + "' (valid: cpu, cuda, auto)");
}

const char* device_name(Device d) {
  return d == Device::cpu ? "cpu" : d == Device::cuda ? "cuda" : "auto";
}

bool cuda_available() {
#ifdef SEKIRYU_HAVE_CUDA
  return detail::cuda_device_count() > 0;
#else
  return false;
#endif
}

std::string cuda_device_name() {
#ifdef SEKIRYU_HAVE_CUDA
  return cuda_available() ? detail::cuda_name() : std::string();
#else
  return {};
#endif
}

double sound_speed(const SceneConfig& s, double fluid_zmin, double fluid_zmax) {
  if (s.eos.c0 > 0) return s.eos.c0;
  const double g = std::sqrt(norm2(s.gravity));
  double href = s.eos.h_ref > 0 ? s.eos.h_ref : (fluid_zmax >= fluid_zmin ? fluid_zmax - fluid_zmin + s.dp : 0.0);
  // Inlets: the reference height covers the deepest inflow too, and c0 is at least ten times the
  // fastest inflow (WCSPH's 1% density variation at Mach 0.1).
  if (s.eos.h_ref <= 0) href = std::max(href, detail::inlet_depth_max(s));
  const double c0 = std::max(s.eos.zeta * std::sqrt(g * href), 10.0 * detail::inlet_speed_max(s));
  if (!(c0 > 0))
    throw InputError(s.file + ": eos.c0 cannot be derived (gravity " + std::to_string(g) +
                     " m/s2, reference height " + std::to_string(href) +
                     " m); set eos.c0 explicitly");
  return c0;
}

// Extrapolated walls push only with the pressure they copy from the flow (no DBC density rise as
// a particle closes in), so a surface box must fill the kernel support under a particle one dp
// off its first layer: with one layer a particle that reaches the layer's plane goes through it
// (the 3-D dam-break tank leaked sand through its floor at dp 0.02 m, docs/validation.md).
namespace {
void check_wall_layers(const SceneConfig& s, double hdp) {
  if (s.walls.pressure != WallPressure::extrapolated) return;
  const int need = int(std::ceil(2.0 * hdp - 1e-9)) - 1;
  for (size_t k = 0; k < s.boundaries.size(); ++k) {
    const BoundaryBox& b = s.boundaries[k];
    if (b.fill != BoxFill::surface || b.layers >= need) continue;
    std::ostringstream os;
    os << (b.line.empty() ? s.file : b.line) << ": boundaries[" << k << "].layers = " << b.layers
       << ": walls.pressure: extrapolated needs at least " << need << " layers at h = " << hdp
       << " dp (walls as deep as the kernel support); set layers: " << need << " or walls.pressure: dbc";
    throw InputError(os.str());
  }
}
}  // namespace

Derived derive(const SceneConfig& s, const ParticleSet& p) {
  Derived d;
  const double hdp = s.kernel.h_over_dp > 0 ? s.kernel.h_over_dp : std::sqrt(double(s.dimension));
  check_wall_layers(s, hdp);
  d.h = hdp * s.dp;
  d.mass = s.eos.rho0 * std::pow(s.dp, s.dimension);
  if (p.size() == 0) throw InputError(s.file + ": the scene makes no particles");
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double fz_lo = 1e300, fz_hi = -1e300;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3d& x = p.pos[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    if (p.kind[i] == uint8_t(Kind::fluid)) {
      fz_lo = std::min(fz_lo, x.z);
      fz_hi = std::max(fz_hi, x.z);
    }
  }
  d.c0 = sound_speed(s, fz_lo, fz_hi);
  d.b = s.eos.rho0 * d.c0 * d.c0 / s.eos.gamma;

  if (s.domain.min && s.domain.max) {
    d.domain_min = *s.domain.min;
    d.domain_max = *s.domain.max;
  } else {
    for (int a = 0; a < 3; ++a)
      if (s.domain.periodic[size_t(a)])
        throw InputError(s.file + ": domain.periodic needs domain.min and domain.max (the period)");
    // Room around the particles; above them as much again as the model is tall, for splashes.
    const Vec3d ext = hi - lo;
    auto margin = [&](double e) { return std::max(2.0 * d.h, 0.1 * e); };
    d.domain_min = {lo.x - margin(ext.x), lo.y - margin(ext.y), lo.z - margin(ext.z)};
    d.domain_max = {hi.x + margin(ext.x), hi.y + margin(ext.y), hi.z + margin(ext.z) + ext.z};
  }
  if (s.dimension == 2) {  // one cell across y
    d.domain_min.y = std::min(lo.y, 0.0) - d.h;
    d.domain_max.y = std::max(hi.y, 0.0) + d.h;
  }
  const int reach = s.neighbours.cells_per_support;
  const double cell = 2.0 * d.h / reach;
  for (int a = 0; a < 3; ++a) {
    const double e = component(d.domain_max, a) - component(d.domain_min, a);
    if (!(e > 0)) throw InputError(s.file + ": domain.max must exceed domain.min on every axis");
    const bool per = s.domain.periodic[size_t(a)];
    int n = per ? int(std::floor(e / cell)) : int(std::ceil(e / cell));
    if (s.dimension == 2 && a == 1) n = 1;
    if (per && n < 2 * reach + 1) {
      std::ostringstream os;
      os << s.file << ": periodic axis " << "xyz"[a] << " is " << e << " m long; it must hold at least "
         << 2 * reach + 1 << " cells of 2h / neighbours.cells_per_support = " << cell << " m";
      throw InputError(os.str());
    }
    n = std::max(n, 1);
    d.ncell[a] = n;
    // Non-periodic axes keep cells of exactly 2h / reach: stretch the domain to whole cells.
    if (!per && !(s.dimension == 2 && a == 1)) {
      const double newmax = component(d.domain_min, a) + n * cell;
      if (a == 0) d.domain_max.x = newmax; else if (a == 1) d.domain_max.y = newmax; else d.domain_max.z = newmax;
    }
  }
  // The cell index holds the occupied run of each (x, y) column: the columns bound its size, not
  // the domain's volume (cell_index.h).
  const double columns = double(d.ncell[0]) * d.ncell[1];
  if (columns > 2.0e9) {
    std::ostringstream os;
    os << s.file << ": the domain needs " << columns << " columns of cells of 2h / neighbours.cells_per_support"
       << " in x and y (at most 2e9); reduce the domain or raise dp";
    throw InputError(os.str());
  }
  check_gauges_in_domain(s.gauges, d.domain_min, d.domain_max, s.dimension, s.file);
  return d;
}

double viscosity_cap(const SceneConfig& s, const Derived& d, const Material& m) {
  const auto& ic = s.integrator;
  // Implicit: no viscous step limit to match, so the cap is a chosen stiffness dt mu / (rho h^2).
  const double coef = s.viscosity.implicit ? s.viscosity.implicit_cap_coef : ic.viscous_dt_coef;
  return m.mu_max > 0 ? m.mu_max : m.rho0 * coef * d.h * d.c0 / ic.cfl;
}

PoreCoefficients pore_coefficients(const SceneConfig& s, const Derived& d, const Material& m) {
  PoreCoefficients c;
  if (m.pore_pressure == PoreForm::off) return c;
  const double gn = std::sqrt(norm2(s.gravity)), g = gn > 0 ? gn : 9.80665;
  const double rho_w = m.pore_fluid_rho0, gamma_w = rho_w * g;
  c.conductivity = m.permeability > 0 ? pore::conductivity_from_permeability(m.permeability, rho_w, g, m.pore_fluid_viscosity)
                                      : m.hydraulic_conductivity;
  const pore::Coefficients f = pore::coefficients(m.pore_pressure == PoreForm::thesis ? pore::thesis : pore::storage,
                                                  c.conductivity, m.porosity, m.water_content, m.water_bulk_modulus,
                                                  m.air_bulk_modulus, gamma_w);
  c.diffusivity = f.diffusivity;
  c.form_stiffness = f.stiffness;
  c.stiffness = std::min(f.stiffness, m.rho0 * d.c0 * d.c0);
  return c;
}

double pore_diffusion_dt(const SceneConfig& s, const Derived& d) {
  double dmax = 0;
  for (const Material& m : s.materials) dmax = std::max(dmax, pore_coefficients(s, d, m).diffusivity);
  return dmax > 0 ? s.pore_water.diffusion_cfl * d.h * d.h / dmax : std::numeric_limits<double>::infinity();
}

RunConstants run_constants(const SceneConfig& s, const Derived& d) {
  RunConstants r;
  r.present = true;
  r.c0 = d.c0;
  r.gamma = s.eos.gamma;
  r.kernel = name_of(s.kernel.kind);
  r.gravity = s.gravity;
  r.domain_min = d.domain_min;
  r.domain_max = d.domain_max;
  for (const Material& m : s.materials) {
    MaterialConstants c;
    c.name = m.name;
    c.law = name_of(m.rheology);
    c.rho0 = m.rho0;
    c.mass = m.rho0 * std::pow(s.dp, s.dimension);  // as the engine's material_params
    c.pore_ratio = m.saturated ? m.pore_fluid_rho0 / m.rho0 : 0.0;
    c.erodible = m.erodible;
    r.materials.push_back(std::move(c));
  }
  r.georef = s.georef.present;
  r.crs = s.georef.crs;
  r.geotransform = s.georef.geotransform;
  r.scene_text = s.text;
  return r;
}

const char* outflow_reason_name(Engine::OutflowReason r) {
  switch (r) {
    case Engine::OutflowReason::xmin: return "xmin";
    case Engine::OutflowReason::xmax: return "xmax";
    case Engine::OutflowReason::ymin: return "ymin";
    case Engine::OutflowReason::ymax: return "ymax";
    case Engine::OutflowReason::zmin: return "zmin";
    case Engine::OutflowReason::zmax: return "zmax";
    case Engine::OutflowReason::off_terrain: return "off_terrain";
    case Engine::OutflowReason::below_terrain: return "below_terrain";
  }
  return "?";
}

std::unique_ptr<Engine> make_engine(const SceneConfig& scene, const ParticleSet& particles,
                                    Device device) {
  for (size_t i = 1; i < particles.size(); ++i)
    if (particles.id[i] <= particles.id[i - 1]) throw InputError(scene.file + ": particles must be in id order");
  if (scene.motions.size() > 16) throw InputError(scene.file + ": at most 16 motions");
  if (device == Device::automatic) device = cuda_available() ? Device::cuda : Device::cpu;
  if (device == Device::cuda) {
#ifdef SEKIRYU_HAVE_CUDA
    if (!cuda_available()) throw InputError("--device cuda: no CUDA device is visible");
    return detail::make_engine_cuda(scene, particles);
#else
    throw InputError("--device cuda: this sekiryu was built without CUDA");
#endif
  }
  return detail::make_engine_cpu(scene, particles);
}

}  // namespace sekiryu
