// The scene schema (scene_schema.h): every key of the scene file once.
#include "scene_schema.h"

#include <string>

namespace sekiryu::scene_io {
namespace {

template <class T> struct MemberOf;
template <class S, class T> struct MemberOf<T S::*> {
  using Owner = S;
  using Type = T;
};
template <auto M> using Owner = typename MemberOf<decltype(M)>::Owner;

template <auto M> void read_value(const Field& f, Owner<M>& s, const Key<Owner<M>>& k, int) {
  if constexpr (std::is_same_v<typename MemberOf<decltype(M)>::Type, bool> ||
                std::is_same_v<typename MemberOf<decltype(M)>::Type, std::string>)
    read(f, s.*M);
  else
    read(f, s.*M, k.range);
}
template <auto M, const auto& N> void read_name(const Field& f, Owner<M>& s, const Key<Owner<M>>&, int) {
  read(f, s.*M, N);
}
template <auto M, Y y> void read_vec(const Field& f, Owner<M>& s, const Key<Owner<M>>&, int dim) {
  read(f, s.*M, dim, y);
}

template <auto M> std::string number_text(const Owner<M>& s) { return num(double(s.*M)); }
template <auto M> std::string int_text(const Owner<M>& s) { return std::to_string(s.*M); }
template <auto M> std::string bool_text(const Owner<M>& s) { return s.*M ? "true" : "false"; }
template <auto M> std::string string_text(const Owner<M>& s) { return yaml_quote(s.*M); }
template <auto M> std::string vector_text(const Owner<M>& s) { return vec_text(s.*M); }
template <auto M, const auto& N> std::string name_text(const Owner<M>& s) { return name_in(N, s.*M); }
template <const auto& N> std::string names_text() {
  std::string v;
  for (const auto& e : N) v += (v.empty() ? "`" : ", `") + std::string(e.name) + "`";
  return v;
}

template <class S>
Key<S> make_key(std::string_view name, std::string_view type, std::string_view unit, Range range,
                std::string_view cond, std::string_view meaning) {
  Key<S> k;
  k.name = name;
  k.type = type;
  k.unit = unit;
  k.range = range;
  k.cond = cond;
  k.meaning = meaning;
  return k;
}

template <auto M>
Key<Owner<M>> num_key(std::string_view name, std::string_view unit, Range r, std::string_view cond,
                      std::string_view note, bool required, bool own_reader, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "number", unit, r, cond, meaning);
  k.note = note;
  k.required = required;
  k.read = own_reader ? nullptr : &read_value<M>;
  k.value = &number_text<M>;
  return k;
}
template <auto M>
Key<Owner<M>> int_key(std::string_view name, std::string_view unit, Range r, std::string_view cond,
                      std::string_view note, bool required, bool own_reader, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "int", unit, r, cond, meaning);
  k.note = note;
  k.required = required;
  k.read = own_reader ? nullptr : &read_value<M>;
  k.value = &int_text<M>;
  return k;
}
template <auto M>
Key<Owner<M>> bool_key(std::string_view name, std::string_view cond, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "bool", "—", {}, cond, meaning);
  k.read = &read_value<M>;
  k.value = &bool_text<M>;
  return k;
}
template <auto M>
Key<Owner<M>> str_key(std::string_view name, std::string_view cond, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "string", "—", {}, cond, meaning);
  k.read = &read_value<M>;
  k.value = &string_text<M>;
  return k;
}
template <auto M, const auto& N>
Key<Owner<M>> name_key(std::string_view name, std::string_view cond, std::string_view note, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "name", "—", {}, cond, meaning);
  k.note = note;
  k.read = &read_name<M, N>;
  k.value = &name_text<M, N>;
  k.names = &names_text<N>;
  return k;
}
template <auto M, Y y>
Key<Owner<M>> vec_key(std::string_view name, std::string_view unit, std::string_view cond, std::string_view meaning) {
  Key<Owner<M>> k = make_key<Owner<M>>(name, "vector", unit, {}, cond, meaning);
  k.read = &read_vec<M, y>;
  k.value = &vector_text<M>;
  return k;
}
// Read by the section's own code; `value` null: not a value of its own (a section or a list).
template <class S>
Key<S> custom_key(std::string_view name, std::string_view type, std::string_view unit, std::string_view cond,
                  std::string_view dflt, bool required, std::string (*value)(const S&), std::string_view meaning) {
  Key<S> k = make_key<S>(name, type, unit, {}, cond, meaning);
  k.dflt = dflt;
  k.required = required;
  k.value = value;
  return k;
}
Key<SceneConfig> section_key(std::string_view name, std::string_view type, std::string_view meaning) {
  return custom_key<SceneConfig>(name, type, "", "", "", false, nullptr, meaning);
}

template <const auto& N, class S> Key<S> with_names(Key<S> k) {
  k.names = &names_text<N>;
  return k;
}
template <class S> Key<S> when(bool (*applies)(const S&), Key<S> k) {
  k.applies = applies;
  return k;
}
bool elastoplastic(const Material& m) { return m.rheology == RheologyKind::elastoplastic; }
bool mu_i(const Material& m) { return m.phi_2 > 0; }
bool pore_on(const Material& m) { return m.pore_pressure != PoreForm::off; }
bool pore_by_conductivity(const Material& m) { return pore_on(m) && !(m.permeability > 0); }
bool pore_by_permeability(const Material& m) { return pore_on(m) && m.permeability > 0; }

std::string opt_vec(const std::optional<Vec3d>& v) { return v ? vec_text(*v) : std::string(); }
std::string domain_min_text(const DomainConfig& d) { return opt_vec(d.min); }
std::string domain_max_text(const DomainConfig& d) { return opt_vec(d.max); }
std::string periodic_text(const DomainConfig& d) {
  std::string v;
  for (int a = 0; a < 3; ++a)
    if (d.periodic[size_t(a)]) v += (v.empty() ? "" : ", ") + std::string(1, "xyz"[a]);
  return "[" + v + "]";
}
std::string outflow_text(const DomainConfig& d) {
  static const char* names[] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  std::string v;
  bool all = true;
  for (size_t f = 0; f < 6; ++f) {
    all = all && d.outflow[f];
    if (d.outflow[f]) v += (v.empty() ? "" : ", ") + std::string(names[f]);
  }
  return "[" + std::string(all ? "all" : v) + "]";
}
std::string terrain_outflow_text(const DomainConfig& d) { return d.terrain_outflow ? "true" : "false"; }
std::string crs_text(const Georef& g) { return g.present ? yaml_quote(g.crs) : std::string(); }
std::string geotransform_text(const Georef& g) {
  if (!g.present) return {};
  std::string v;
  for (double x : g.geotransform) v += (v.empty() ? "" : ", ") + num(x);
  return "[" + v + "]";
}
std::string fluid_min_text(const FluidBox& b) { return vec_text(b.min); }
std::string fluid_max_text(const FluidBox& b) { return vec_text(b.max); }
std::string fluid_material_text(const FluidBox& b) { return b.material.empty() ? std::string() : yaml_quote(b.material); }
std::string boundary_min_text(const BoundaryBox& b) { return vec_text(b.min); }
std::string boundary_max_text(const BoundaryBox& b) { return vec_text(b.max); }
std::string faces_text(const BoundaryBox& b) {
  std::string v;
  for (const auto& f : kFaces)
    if (b.faces.*(f.value)) v += (v.empty() ? "" : ", ") + std::string(f.name);
  return "[" + v + "]";
}
std::string boundary_motion_text(const BoundaryBox& b) { return b.motion.empty() ? std::string() : yaml_quote(b.motion); }
std::string motion_name_text(const Motion& m) { return yaml_quote(m.name); }
std::string gauge_name_text(const GaugeConfig& g) { return yaml_quote(g.name); }
std::string gauge_type_text(const GaugeConfig& g) { return name_in(kGaugeKinds, g.type); }
std::string gauge_position_text(const GaugeConfig& g) { return vec_text(g.position); }
std::string gauge_point_text(const GaugeConfig& g) { return vec_text(g.point); }
std::string gauge_normal_text(const GaugeConfig& g) { return vec_text(g.normal); }
std::string gauge_min_text(const GaugeConfig& g) { return opt_vec(g.min); }
std::string gauge_max_text(const GaugeConfig& g) { return opt_vec(g.max); }
bool point_gauge(const GaugeConfig& g) { return g.type == GaugeKind::point; }
bool section_gauge(const GaugeConfig& g) { return g.type == GaugeKind::section; }
bool not_point_gauge(const GaugeConfig& g) { return g.type != GaugeKind::point; }
std::string material_name_text(const Material& m) { return yaml_quote(m.name); }
std::string inlet_name_text(const Inlet& i) { return yaml_quote(i.name); }
std::string inlet_material_text(const Inlet& i) { return i.material.empty() ? std::string() : yaml_quote(i.material); }
std::string inlet_from_text(const Inlet& i) { return xy_text(i.from); }
std::string inlet_to_text(const Inlet& i) { return xy_text(i.to); }
std::string inlet_direction_text(const Inlet& i) { return norm2(i.direction) > 0 ? xy_text(i.direction) : std::string(); }
std::string inlet_hydrograph_text(const Inlet& i) {
  std::string v;
  for (const auto& p : i.hydrograph) v += (v.empty() ? "[" : ", [") + num(p[0]) + ", " + num(p[1]) + "]";
  return "[" + v + "]";
}
std::string particles_text(const SceneConfig& s) { return s.particles_file.empty() ? std::string() : yaml_quote(s.particles_file); }

}  // namespace

std::string yaml_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    o.push_back(c);
    if (c == '\'') o.push_back('\'');
  }
  return o + "'";
}

std::string vec_text(const Vec3d& v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }
std::string xy_text(const Vec3d& v) { return "[" + num(v.x) + ", " + num(v.y) + "]"; }

const std::vector<Key<SceneConfig>>& top_keys() {
  static const std::vector<Key<SceneConfig>> keys = {
      str_key<&SceneConfig::name>("name", "non-empty, ≤ 255 characters",
              "Run name; the default output folder is `runs/<name>`"),
      int_key<&SceneConfig::dimension>("dimension", "—", {.lo = 2, .hi = 3}, "", "", false, false,
              "3-D, or 2-D in the x-z plane"),
      num_key<&SceneConfig::dp>("dp", "m", kPositive, "", "", true, false,
              "Initial particle spacing (lattice step)"),
      vec_key<&SceneConfig::gravity, Y::must_be_zero>("gravity", "m/s²", "",
              "Body acceleration"),
      section_key("time", "mapping", "See `time` below; `end` is required"),
      section_key("kernel", "mapping", "See `kernel` below"),
      section_key("eos", "mapping", "See `eos` below"),
      section_key("viscosity", "mapping", "See `viscosity` below"),
      section_key("walls", "mapping", "See `walls` below"),
      section_key("pore_water", "mapping", "See `pore_water` below: how the transported pore pressure of `materials[].pore_pressure` is solved"),
      section_key("density_diffusion", "mapping", "See `density_diffusion` below"),
      section_key("integrator", "mapping", "See `integrator` below"),
      section_key("neighbours", "mapping", "See `neighbours` below"),
      section_key("domain", "mapping", "See `domain` below"),
      section_key("output", "mapping", "See `output` below"),
      custom_key<SceneConfig>("fluid", "list", "", "≥ 1 entry", "**required** unless `particles`", false, nullptr,
              "Fluid boxes, `fluid[i]` below"),
      custom_key<SceneConfig>("boundaries", "list", "", "", "empty", false, nullptr, "Boundary boxes, `boundaries[i]` below"),
      custom_key<SceneConfig>("motions", "list", "", "≤ 16 entries, with `inlets`", "empty", false, nullptr, "Named prescribed motions, `motions[i]` below"),
      custom_key<SceneConfig>("materials", "list", "", "≤ 8 entries", "empty", false, nullptr,
              "Materials (rheology, yield, erodible beds; [rheology.md](rheology.md)), `materials[i]` below. Empty: one Newtonian phase from `eos` and `viscosity`, and the rheology module costs nothing"),
      custom_key<SceneConfig>("particles", "string", "—", "an HDF5 file", "—", false, &particles_text,
              "Prepared particles (snapshot format, e.g. from `sekiryu prepare`) instead of `fluid`/`boundaries` boxes; relative paths are relative to the scene file; its `dp` must equal the scene's"),
      custom_key<SceneConfig>("georef", "mapping", "", "", "absent", false, nullptr, "Where x, y sit on the Earth; see `georef` below"),
      custom_key<SceneConfig>("gauges", "list", "", "≤ 100000 entries", "empty", false, nullptr,
              "Measuring points, walls and sections, checked with the scene and evaluated by the products (`sekiryu export`, `sekiryu gauges`), never by the solver; `gauges[i]` below"),
      custom_key<SceneConfig>("inlets", "list", "", "", "empty", false, nullptr,
              "Hydrograph inlets: material fed through a cross-section of the terrain at a discharge Q(t), `inlets[i]` below"),
  };
  return keys;
}

const std::vector<Key<SceneConfig>>& time_keys() {
  static const std::vector<Key<SceneConfig>> keys = {
      num_key<&SceneConfig::t_end>("end", "s", kPositive, "", "", true, false,
              "Simulated end time"),
  };
  return keys;
}

const std::vector<Key<KernelConfig>>& kernel_keys() {
  static const std::vector<Key<KernelConfig>> keys = {
      name_key<&KernelConfig::kind, kKernels>("type", "", "",
              "Smoothing kernel"),
      num_key<&KernelConfig::h_over_dp>("h_over_dp", "—", {}, "0 (the default), or [0.5, 4]", "", false, true,
              "Smoothing length h / dp. 0 means the default: √3 in 3-D, √2 in 2-D"),
  };
  return keys;
}

const std::vector<Key<EosConfig>>& eos_keys() {
  static const std::vector<Key<EosConfig>> keys = {
      num_key<&EosConfig::rho0>("rho0", "kg/m³", kPositive, "", "", false, false,
              "Reference density"),
      num_key<&EosConfig::gamma>("gamma", "—", {.lo = 1}, "", "", false, false,
              "Polytropic exponent"),
      num_key<&EosConfig::c0>("c0", "m/s", kNonNegative, "", "", false, false,
              "Speed of sound. 0 means c0 = zeta · √(\\|g\\| · h_ref)"),
      num_key<&EosConfig::zeta>("zeta", "—", kPositive, "", "", false, false,
              "Coefficient of sound, used when `c0` is 0"),
      num_key<&EosConfig::h_ref>("h_ref", "m", kNonNegative, "", "", false, false,
              "Reference depth for c0. 0 means the height of the tallest fluid box"),
  };
  return keys;
}

const std::vector<Key<ViscosityConfig>>& viscosity_keys() {
  static const std::vector<Key<ViscosityConfig>> keys = {
      name_key<&ViscosityConfig::kind, kViscosities>("model", "", "",
              "Viscosity model"),
      num_key<&ViscosityConfig::alpha>("alpha", "—", kNonNegative, "", "", false, false,
              "Artificial viscosity coefficient"),
      num_key<&ViscosityConfig::nu>("nu", "m²/s", kNonNegative, "> 0 for `laminar`, `laminar_sps`", "", false, false,
              "Kinematic viscosity"),
      num_key<&ViscosityConfig::cs>("cs", "—", kNonNegative, "", "", false, false,
              "Smagorinsky constant (SPS)"),
      num_key<&ViscosityConfig::ci>("ci", "—", kNonNegative, "", "", false, false,
              "Yoshizawa constant (SPS)"),
      bool_key<&ViscosityConfig::boundary>("boundary", "",
              "Also apply viscosity between fluid and boundary particles"),
      name_key<&ViscosityConfig::pair_mean, kPairMeans>("pair_mean", "", "",
              "With materials: how the viscous term combines two particles' effective viscosities (twice this mean stands for mu_i + mu_j). Harmonic: most accurate at coarse resolution and carries stress across phase interfaces as layers in series; arithmetic: better once a yield surface is resolved by 40+ particles, and with `renormalise: true` within 3% of the exact Bingham channel at 80 ([validation.md](validation.md), Bingham Poiseuille). No per-particle cost either way"),
      name_key<&ViscosityConfig::wall_velocity, kWallVelocities>("wall_velocity", "", "",
              "The velocity wall particles show the viscous terms (and the shear rate of the rheology). `own`: their own (DBC; no-slip sits on the first wall row's centres, and the first fluid rows slip a little). `extrapolated`: 2 v_wall minus the kernel-weighted mean velocity of the fluid around the wall particle (Adami, Hu & Adams 2012), which puts no-slip on the wall surface half a spacing beyond the fluid; costs one more neighbour sweep over the wall particles per force evaluation and 12 bytes per particle. Pressure and continuity still see the wall's own velocity"),
      bool_key<&ViscosityConfig::renormalise>("renormalise", "",
              "Scale each fluid particle's laminar / rheology viscous acceleration by d / sum_j V_j r_ij . (-grad W_ij) (the kernel's second moment over its actual neighbours, walls included; at most 2x where the support is truncated), so that the Morris Laplacian is exact for quadratic fields on the particles' own arrangement (on a square 2-D lattice at h = sqrt(2) dp the sum is 0.992 d: without it the viscosity acts ~1% low). No field; a few operations per pair. Artificial viscosity is not scaled"),
      bool_key<&ViscosityConfig::implicit>("implicit", "",
              "With materials: the viscous (Morris) term by backward Euler after the explicit update, solved by conjugate gradients over the neighbours ([rheology.md](rheology.md#implicit-viscosity)). No viscous time-step limit, so a yield-stress material keeps a cap far above the explicit one (`implicit_cap_coef`) at any dp; costs 40 bytes a particle and one neighbour sweep per iteration (the run log reports the iterations). Needs `integrator.scheme: symplectic`; not with `renormalise`"),
      num_key<&ViscosityConfig::implicit_cap_coef>("implicit_cap_coef", "—", kPositive, "", "", false, false,
              "With `implicit: true`: the automatic `materials[].mu_max` is `rho0 · implicit_cap_coef · h · c0 / integrator.cfl`, i.e. dt · mu_max / (rho0 h²) = this coefficient at the acoustic step (the explicit cap's is `integrator.viscous_dt_coef`, 0.125). The iterations grow as its square root"),
      num_key<&ViscosityConfig::implicit_tolerance>("implicit_tolerance", "—", {.lo = 1e-12, .hi = 0.1}, "", "", false, false,
              "With `implicit: true`: the solve stops when the mass-weighted residual velocity is this fraction of the moving particles' RMS velocity"),
      int_key<&ViscosityConfig::implicit_max_iterations>("implicit_max_iterations", "—", {.lo = 1, .hi = 100000}, "", "", false, false,
              "With `implicit: true`: iterations per step at most; a step that stops here keeps its last iterate, and the run log counts it"),
  };
  return keys;
}

const std::vector<Key<WallsConfig>>& walls_keys() {
  static const std::vector<Key<WallsConfig>> keys = {
      name_key<&WallsConfig::pressure, kWallPressures>("pressure", "", "",
              "The wall particles' pressure. `dbc`: their density integrated by continuity from the fluid around them, never below `eos.rho0` (dynamic boundary condition); a flow sliding over a wall pumps it up (approach raises it, the clamp keeps it when the flow moves on), which lifts a thin sheet off the floor. `extrapolated`: at each force evaluation p_w = (sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf) / sum_f W_wf over the fluid around the wall particle, >= 0 (Adami, Hu & Adams 2012), stored as its density through the wall EOS; costs one neighbour sweep over the wall particles per evaluation, no field. Hydrostatic tank: the bottom wall row reads rho0 g d within 1.3% ([validation.md](validation.md)). Recommended with `rheology: elastoplastic`, whose yield pressure then reads the walls too (a consistent p' at the floor; [rheology.md](rheology.md)). Surface boxes need `layers` >= ceil(2 h / dp) - 1 (2 at the 2-D default h = sqrt(2) dp, 3 at the 3-D default sqrt(3) dp), else the scene is refused naming the box: an extrapolated wall does not stiffen as a particle closes in, so one layer lets particles through it (the 3-D tank's floor leaked sand at dp 0.02 m; [validation.md](validation.md), CPU against CUDA). Solid boxes: draw them at least that deep"),
  };
  return keys;
}

const std::vector<Key<PoreWaterConfig>>& pore_water_keys() {
  static const std::vector<Key<PoreWaterConfig>> keys = {
      name_key<&PoreWaterConfig::laplacian, kPoreLaplacians>("laplacian", "", "",
              "The Laplacian of the diffusion term ([pore_pressure.md](pore_pressure.md#laplacians)). `naive`: Asai et al. 2023 (4.21-4.27) on the corrected kernel gradient, exact for a linear field at any arrangement (a hydrostatic bed stays hydrostatic up to its free surface); `brookshaw`: 4.19, the pair form, 0th order on disordered particles and wrong at a truncated support. Both in one neighbour sweep, no field"),
      num_key<&PoreWaterConfig::diffusion_cfl>("diffusion_cfl", "—", {.lo = 1e-3, .hi = 0.25}, "", "", false, false,
              "The explicit diffusion sub-step is at most this times h² / D (D the largest diffusivity of the scene's materials); the explicit scheme is stable below about 0.29-0.32 (the Brookshaw operator's largest eigenvalue on a lattice, 2-D and 3-D, h = 1.2-2 dp)"),
      int_key<&PoreWaterConfig::max_substeps>("max_substeps", "—", {.lo = 1, .hi = 1000}, "", "", false, false,
              "Diffusion sub-steps per time step at most; beyond it the diffusion limit shortens the time step itself. Under `integrator.dt_fixed` the step is kept and the sub-steps are as many as it needs"),
      int_key<&PoreWaterConfig::relax_max_iterations>("relax_max_iterations", "—", {.lo = 1, .hi = 100000000}, "", "", false, false,
              "`pore_pressure_start: drained`: diffusion sweeps before t = 0 at most (each one neighbour sweep, at the diffusion sub-step); the run stops with an error naming the residual if the field has not settled by then"),
      num_key<&PoreWaterConfig::relax_tolerance>("relax_tolerance", "—", {.lo = 1e-8, .hi = 0.1}, "", "", false, false,
              "`pore_pressure_start: drained`: the relaxation stops once max |dp_w/dt| times the pseudo-time relaxed, an upper estimate of what is left to relax once that time passes the field's slowest decay time, is below this share of the largest |p_w|"),
  };
  return keys;
}

const std::vector<Key<DensityDiffusionConfig>>& density_diffusion_keys() {
  static const std::vector<Key<DensityDiffusionConfig>> keys = {
      name_key<&DensityDiffusionConfig::kind, kDiffusions>("model", "", "",
              "Density diffusion term"),
      num_key<&DensityDiffusionConfig::delta>("delta", "—", {.lo = 0, .hi = 1}, "", "", false, false,
              "Diffusion coefficient δ"),
  };
  return keys;
}

const std::vector<Key<IntegratorConfig>>& integrator_keys() {
  static const std::vector<Key<IntegratorConfig>> keys = {
      name_key<&IntegratorConfig::kind, kIntegrators>("scheme", "", "",
              "Time integration scheme"),
      int_key<&IntegratorConfig::verlet_ns>("verlet_ns", "—", {.lo = 1}, "", "", false, false,
              "Verlet: take an Euler step every Ns steps"),
      num_key<&IntegratorConfig::cfl>("cfl", "—", kFraction, "", "", false, false,
              "Courant number for the variable dt"),
      num_key<&IntegratorConfig::viscous_dt_coef>("viscous_dt_coef", "—", kFraction, "", "", false, false,
              "Viscous limit dt ≤ coef · h² / nu"),
      num_key<&IntegratorConfig::dt_fixed>("dt_fixed", "s", kNonNegative, "", "", false, false,
              "A value > 0 fixes dt and turns off the variable dt"),
      num_key<&IntegratorConfig::dt_min>("dt_min", "s", kPositive, "", "", false, false,
              "The run stops if dt falls below this"),
  };
  return keys;
}

const std::vector<Key<NeighbourConfig>>& neighbours_keys() {
  static const std::vector<Key<NeighbourConfig>> keys = {
      int_key<&NeighbourConfig::cells_per_support>("cells_per_support", "—", {.lo = 1, .hi = 3}, "", "", false, false,
              "Cells of 2h / this value; each particle scans (2 n + 1)^d cells. 2 tests about 40% fewer candidate pairs than 1 (faster on CPU and GPU, docs/performance.md) at the cost of 8x more cells"),
      name_key<&NeighbourConfig::activity, kActivities>("activity", "", "",
              "Fixed boundary particles (terrain, walls, dams) with no fluid particle in their neighbour cells skip the step's neighbour sweeps: everything they would compute there is zero, so results are identical, bit for bit, whichever is chosen. `on` pays where the fixed boundary is most of the scene (a terrain far from the flow: the gully at dp 0.5 m runs 5 s in 12.1 s instead of 17.6 s on an H200, docs/performance.md) and costs a few percent where the flow fills its walls (the dam break); `auto` turns it on when fixed boundary particles are more than half the particles; `off` sweeps every particle. The run log and `sekiryu bench` report the share of particles that swept"),
  };
  return keys;
}

const std::vector<Key<DomainConfig>>& domain_keys() {
  static const std::vector<Key<DomainConfig>> keys = {
      custom_key<DomainConfig>("min", "vector", "m", "min < max on every axis in use; give both `min` and `max` or neither", "particle bounding box plus a margin", false, &domain_min_text,
              "Lower corner of the domain"),
      custom_key<DomainConfig>("max", "vector", "m", "(as `min`)", "(as `min`)", false, &domain_max_text,
              "Upper corner of the domain"),
      custom_key<DomainConfig>("periodic", "list of names", "—", "`x`, `y`, `z` (no `y` in 2-D)", "", false, &periodic_text,
              "Periodic axes"),
      custom_key<DomainConfig>("outflow", "list of names", "—", "`xmin`, `xmax`, `ymin`, `ymax`, `zmin`, `zmax`, `all` (the faces of every axis that is not periodic); not a periodic axis' faces by name", "[] (none)", false, &outflow_text,
              "Faces through which the flow leaves: a fluid or bed particle that crosses one is taken out of the simulation and counted (the run log, `outflow.csv`, `left_m3` in the volume products). Crossing any other face stops the run with the particle named, as without the key. `sekiryu prepare` writes `[all]`"),
      custom_key<DomainConfig>("terrain_outflow", "bool", "—", "", "false", false, &terrain_outflow_text,
              "Terrain scenes: a fluid particle over a grid column that holds no fixed boundary particle (it left the computation area) or more than 2h below the lowest fixed boundary particle of its column (it fell through the terrain) is taken out and counted as outflow. Needs grid cells at least dp wide. One float per grid column, one read per fluid particle per step. `sekiryu prepare` writes `true`"),
  };
  return keys;
}

const std::vector<Key<OutputConfig>>& output_keys() {
  static const std::vector<Key<OutputConfig>> keys = {
      num_key<&OutputConfig::every>("every", "s", kNonNegative, "time.end / every ≤ 100000 snapshots", "", false, false,
              "Simulated time between snapshots. 0 writes only the last one"),
      bool_key<&OutputConfig::vtk>("vtk", "",
              "Also write `.vtu` + `.pvd` files next to the HDF5 snapshots"),
  };
  return keys;
}

const std::vector<Key<Georef>>& georef_keys() {
  static const std::vector<Key<Georef>> keys = {
      custom_key<Georef>("crs", "string", "—", "WKT or a definition GDAL reads (`EPSG:32725`)", "", true, &crs_text,
              "CRS of x, y (projected, metres); z is elevation"),
      custom_key<Georef>("geotransform", "list of 6 numbers", "m", "GDAL order: x0, dx, rx, y0, ry, dy", "", true, &geotransform_text,
              "The DTM grid, so that products land on it"),
  };
  return keys;
}

const std::vector<Key<FluidBox>>& fluid_keys() {
  static const std::vector<Key<FluidBox>> keys = {
      custom_key<FluidBox>("min", "vector", "m", "min < max on every axis in use", "", true, &fluid_min_text,
              "Lower corner"),
      custom_key<FluidBox>("max", "vector", "m", "", "", true, &fluid_max_text,
              "Upper corner"),
      vec_key<&FluidBox::velocity, Y::must_be_zero>("velocity", "m/s", "",
              "Initial velocity"),
      bool_key<&FluidBox::hydrostatic>("hydrostatic", "",
              "Set the initial density from the hydrostatic (Tait) profile (each box from its own top with its material's `rho0`, plus the weight of any fluid box lying above it, e.g. water over a bed)"),
      custom_key<FluidBox>("material", "string", "—", "a `name` from `materials`", "the first material", false, &fluid_material_text,
              "Material of the box; an `erodible` material makes a bed (particles held in place until they yield). Refused when there are no materials"),
  };
  return keys;
}

const std::vector<Key<BoundaryBox>>& boundary_keys() {
  static const std::vector<Key<BoundaryBox>> keys = {
      custom_key<BoundaryBox>("min", "vector", "m", "min < max on every axis in use", "", true, &boundary_min_text,
              "Lower corner"),
      custom_key<BoundaryBox>("max", "vector", "m", "", "", true, &boundary_max_text,
              "Upper corner"),
      name_key<&BoundaryBox::fill, kFills>("fill", "", "",
              "Draw only the chosen faces, or fill the whole box"),
      custom_key<BoundaryBox>("faces", "list of names", "—", "`xmin`, `xmax`, `ymin`, `ymax`, `zmin`, `zmax`", "all six", false, &faces_text,
              "Faces drawn by a surface box. Leave out `zmax` for an open tank"),
      int_key<&BoundaryBox::layers>("layers", "—", {.lo = 1, .hi = 10}, "", "", false, false,
              "Surface boxes: number of layers drawn outward from each face. With `walls.pressure: extrapolated` at least ceil(2 h / dp) - 1 (see `walls`)"),
      custom_key<BoundaryBox>("motion", "string", "—", "a `name` from `motions`", "none (fixed)", false, &boundary_motion_text,
              "Moves the box with that motion"),
  };
  return keys;
}

const std::vector<Key<Motion>>& motion_keys() {
  static const std::vector<Key<Motion>> keys = {
      custom_key<Motion>("name", "string", "—", "non-empty, unique, ≤ 255 characters", "", true, &motion_name_text,
              "Name used by `boundaries[i].motion`"),
      vec_key<&Motion::velocity, Y::must_be_zero>("velocity", "m/s", "",
              "Velocity between `start` and `end`; at rest at other times"),
      num_key<&Motion::t_start>("start", "s", {}, "", "", false, false,
              "Start time"),
      num_key<&Motion::t_end>("end", "s", {}, "> start", "", false, false,
              "End time"),
  };
  return keys;
}

// Read by read_gauges (scene_yaml.cpp): which keys a gauge takes depends on its type.
const std::vector<Key<GaugeConfig>>& gauge_keys() {
  static const std::vector<Key<GaugeConfig>> keys = {
      custom_key<GaugeConfig>("name", "string", "—", "non-empty, unique, ≤ 255 characters, no `/` or `\\`", "", true, &gauge_name_text,
              "File name part: `gauges_<name>.csv`"),
      with_names<kGaugeKinds>(custom_key<GaugeConfig>("type", "name", "—", "", "", true, &gauge_type_text,
              "`point`: pressure, pore pressure, velocity and flow depth at a point; `wall`: force of the flow on the boundary particles in a box (N; N/m in 2-D); `section`: discharge through a plane (m³/s; m²/s in 2-D)")),
      when(&point_gauge, custom_key<GaugeConfig>("position", "vector", "m", "`point` only; inside the domain", "**required**", false,
              &gauge_position_text, "The point ([x, z] allowed in 2-D)")),
      when(&section_gauge, custom_key<GaugeConfig>("point", "vector", "m", "`section` only; inside the domain", "**required**", false,
              &gauge_point_text, "A point of the plane")),
      when(&not_point_gauge, custom_key<GaugeConfig>("normal", "vector", "—", "`wall`, `section`; non-zero; y = 0 in 2-D", "**required**", false,
              &gauge_normal_text, "Wall: the direction of the force reported, from the flow into the wall; section: the plane's normal, positive discharge along it")),
      when(&not_point_gauge, custom_key<GaugeConfig>("min", "vector", "m", "`wall`, `section`; ≤ `max`; overlapping the domain", "wall: **required**; section: unbounded", false,
              &gauge_min_text, "Lower corner of the box: a wall gauge's particles (put it around the fluid-facing layer), a section's extent (e.g. a channel's cross-section)")),
      when(&not_point_gauge, custom_key<GaugeConfig>("max", "vector", "m", "`wall`, `section`; ≥ `min`", "wall: **required**; section: unbounded", false,
              &gauge_max_text, "Upper corner of the box (as `min`)")),
  };
  return keys;
}

// Read by read_inlets (scene_yaml.cpp): points are [x, y], and the section's rules cross keys.
const std::vector<Key<Inlet>>& inlet_keys() {
  static const std::vector<Key<Inlet>> keys = {
      custom_key<Inlet>("name", "string", "—", "non-empty, unique, ≤ 255 characters", "", true, &inlet_name_text,
              "Names the inlet in messages"),
      custom_key<Inlet>("material", "string", "—", "a `name` from `materials`", "the first material", false, &inlet_material_text,
              "What flows in"),
      custom_key<Inlet>("from", "[x, y]", "m", "inside the domain, over the terrain", "**required**", false, &inlet_from_text,
              "One end of the cross-section the flow enters through (2-D: the section's x, y = 0)"),
      custom_key<Inlet>("to", "[x, y]", "m", "3-D: ≠ `from`; 2-D: omit (or = `from`)", "**required** in 3-D", false, &inlet_to_text,
              "The other end. The flow enters over the section's full width, in columns dp apart"),
      custom_key<Inlet>("direction", "[x, y]", "—", "non-zero; not along the section", "the section's normal, downhill", false,
              &inlet_direction_text, "Horizontal direction of the inflow; it runs parallel to the terrain (the mean slope under the inlet)"),
      num_key<&Inlet::speed>("speed", "m/s", kPositive, "", "", false, false,
              "Speed of the inflow along the terrain; with Q it sets the depth Q / (speed x width)"),
      custom_key<Inlet>("hydrograph", "list of [t, Q]", "s, m³/s (2-D: m²/s)", "≥ 1 point; t ≥ 0, increasing; Q ≥ 0", "**required**", false,
              &inlet_hydrograph_text, "Discharge through the section over time, linear between the points and 0 before the first and after the last"),
  };
  return keys;
}

const std::vector<Key<Material>>& material_keys() {
  static const std::vector<Key<Material>> keys = {
      custom_key<Material>("name", "string", "—", "non-empty, unique, ≤ 255 characters", "", true, &material_name_text,
              "Name used by `fluid[i].material` (and by `sekiryu prepare`)"),
      num_key<&Material::rho0>("rho0", "kg/m³", kPositive, "", "", false, false,
              "Reference density of this phase (its own Tait EOS, one `c0` for all)"),
      name_key<&Material::rheology, kRheologies>("rheology", "", "",
              "Effective-viscosity law; `elastoplastic`: no viscosity, an elastic deviatoric stress bounded by the yield stress ([rheology.md](rheology.md#elastoplastic-granular-material)) for dry granular material; not with `erodible` or `deposit_speed`. Costs 24 bytes per particle when any material uses it"),
      num_key<&Material::mu>("mu", "Pa s (HB, HBP: Pa sⁿ)", kNonNegative, "", "", false, false,
              "Newtonian viscosity; Bingham plastic viscosity; HB/HBP consistency K; Cross zero-shear viscosity"),
      num_key<&Material::mu_inf>("mu_inf", "Pa s", kNonNegative, "≤ `mu`", "", false, false,
              "Cross high-shear viscosity"),
      num_key<&Material::n>("n", "—", {.lo = 0.1, .hi = 3.0}, "", "", false, false,
              "Flow index (HB, HBP); Cross exponent"),
      num_key<&Material::m>("m", "s", kPositive, "", "", false, false,
              "Papanastasiou exponent (HBP)"),
      num_key<&Material::mu_max>("mu_max", "Pa s", kNonNegative, "", "(automatic)", false, false,
              "Effective-viscosity cap. Automatic: `rho0 integrator.viscous_dt_coef h c0 / integrator.cfl`, where the viscous time-step limit equals the acoustic one; with `viscosity.implicit: true`, `viscosity.implicit_cap_coef` in place of `viscous_dt_coef`. Newtonian materials are never capped below `mu`"),
      name_key<&Material::yield, kYields>("yield", "", "",
              "Yield stress: `tau_y`, or from the effective pressure p' (3-D or plane-strain Drucker-Prager by `dimension`)"),
      num_key<&Material::tau_y>("tau_y", "Pa", kNonNegative, "", "", false, false,
              "Constant yield stress (`bingham` and a constant-yield `elastoplastic` need > 0)"),
      num_key<&Material::cohesion>("cohesion", "Pa", kNonNegative, "", "", false, false,
              "c of Mohr-Coulomb / Drucker-Prager"),
      num_key<&Material::phi>("phi", "degrees", {.lo = 0, .hi = 89}, "", "", false, false,
              "Friction angle (with `phi_2`: the static friction angle, mu_s = tan `phi` for `mohr_coulomb`)"),
      bool_key<&Material::erodible>("erodible", "needs a yield-stress rheology",
              "Bed: particles start held (kind 3) and join the flow when they yield"),
      num_key<&Material::porosity>("porosity", "—", {.lo = 0, .hi = 1, .hi_open = true}, "", "", false, false,
              "Pore volume fraction"),
      num_key<&Material::water_content>("water_content", "—", {.lo = 0, .hi = 1}, "≤ `porosity`", "", false, false,
              "Volumetric water content"),
      bool_key<&Material::saturated>("saturated", "",
              "Yield on p' = p - p_w with the saturated pore pressure of 3.16: p' = p (1 - `pore_fluid_rho0`/`rho0`)"),
      num_key<&Material::pore_fluid_rho0>("pore_fluid_rho0", "kg/m³", kPositive, "< `rho0` when saturated", "", false, false,
              "Pore water reference density"),
      name_key<&Material::pore_pressure, kPoreForms>("pore_pressure", "yield-stress rheology; not with `saturated`", "(off)",
              "Transported pore-water pressure p_w ([pore_pressure.md](pore_pressure.md)): dp_w/dt = D lap p_w + E eps_v_dot, and the yield stress reads p' = p - p_w. `thesis`: D = K_w k / (n_w gamma_w), E = K_w / (n [n_w + (n - n_w) K_w / K_a]) (4.17-4.18); `storage`: S = n_w / K_w + (n - n_w) / K_a, D = k / (gamma_w S), E = 1 / S. They coincide at `water_content` = `porosity`. E is capped at the mixture's numerical bulk modulus rho0 c0² (the pore water cannot carry more than the load). Needs `porosity` > 0, `water_content` > 0 and `hydraulic_conductivity` or `permeability`. Costs 8 bytes per particle (p_w and its rate) and one neighbour sweep per diffusion sub-step when any material sets it"),
      when(&pore_by_conductivity, num_key<&Material::hydraulic_conductivity>("hydraulic_conductivity", "m/s", kNonNegative, "with `pore_pressure`; not with `permeability`", "", false, false,
              "Darcy's hydraulic conductivity k (the thesis's tables write m² for it, its equations need m/s)")),
      when(&pore_by_permeability, num_key<&Material::permeability>("permeability", "m²", kNonNegative, "with `pore_pressure`; not with `hydraulic_conductivity`", "", false, false,
              "Intrinsic permeability kappa: k = kappa `pore_fluid_rho0` g / `pore_fluid_viscosity`")),
      when(&pore_by_permeability, num_key<&Material::pore_fluid_viscosity>("pore_fluid_viscosity", "Pa s", kPositive, "with `permeability`", "", false, false,
              "Dynamic viscosity of the pore fluid")),
      when(&pore_on, num_key<&Material::water_bulk_modulus>("water_bulk_modulus", "Pa", kPositive, "with `pore_pressure`", "", false, false,
              "Bulk modulus of the pore water K_w")),
      when(&pore_on, name_key<&Material::pore_pressure_start, kPoreStarts>("pore_pressure_start", "with `pore_pressure`", "",
              "Where p_w starts ([pore_pressure.md](pore_pressure.md#the-equation)). `static`: the static share (`water_content`/`porosity`)(`pore_fluid_rho0`/`rho0`) of each particle's pressure (hydrostatic in a saturated bed with a free surface), the walls continuing it; `zero`: 0, the walls no-flux (an unsaturated bed with no water table: its pore pressure comes only from the loading); `drained`: the static share relaxed before t = 0 by the diffusion alone (no strain term) to its steady state, so that a bed under free water starts in equilibrium with it instead of taking the water in over the first second (a restart reads the field instead). The relaxation's sweeps are logged; `pore_water.relax_max_iterations`, `relax_tolerance`")),
      when(&pore_on, num_key<&Material::air_bulk_modulus>("air_bulk_modulus", "Pa", kPositive, "with `pore_pressure`", "", false, false,
              "Bulk modulus of the pore air K_a (isothermal air at atmospheric pressure)")),

      num_key<&Material::deposit_speed>("deposit_speed", "m/s", kNonNegative, "yield-stress rheology only", "(off)", false, false,
              "Deposition: a particle that has flowed faster than this and is back below it comes to rest and is held like a bed particle until a flow faster than this sweeps it and its strain test passes ([rheology.md](rheology.md#deposition)); 0 keeps the capped law's creep. Costs 2 bytes per particle when any material sets it"),
      when(&elastoplastic, num_key<&Material::shear_modulus>("shear_modulus", "Pa", kNonNegative, "`elastoplastic` only", "(automatic)", false, false,
              "Elastic shear modulus G. Automatic: Poisson's ratio 0.3 on the EOS bulk modulus rho0 c0², G = 0.46 rho0 c0² (a numerical stiffness like `c0`, not the soil's). The time step's acoustic limit uses the P-wave speed sqrt(c0² + 4 G / (3 rho0)); a stiffer G costs steps but shrinks the tau²/G normal-stress offset of steady shear (rheology.md#rate-dependent-friction-mui)")),
      when(&mu_i, num_key<&Material::phi_2>("phi_2", "degrees", {.lo = 0, .hi = 89}, "> `phi`; `elastoplastic` with `mohr_coulomb` or `drucker_prager` only; needs `grain_diameter`", "(off)", false, false,
              "Rate-dependent friction mu(I) ([rheology.md](rheology.md#rate-dependent-friction-mui)): the friction angle at high inertial number; the yield criterion's friction coefficient goes from `phi`'s at I = 0 to `phi_2`'s as I / (`i0` + I). No per-particle field")),
      when(&mu_i, num_key<&Material::i0>("i0", "—", kPositive, "needs `phi_2`", "", false, false,
              "Inertial number at which the friction is half-way (Jop, Forterre & Pouliquen 2006, glass beads)")),
      when(&mu_i, num_key<&Material::grain_diameter>("grain_diameter", "m", kNonNegative, "> 0 with `phi_2`; needs `phi_2`", "", false, false,
              "Grain size d of the inertial number I = gamma_dot d / sqrt(p' / rho_s)")),
      when(&mu_i, num_key<&Material::grain_density>("grain_density", "kg/m³", kNonNegative, "needs `phi_2`", "(= `rho0`)", false, false,
              "Density rho_s of the grains themselves (the bulk `rho0` is about 0.6 rho_s for a dense packing)")),
      when(&elastoplastic, name_key<&Material::velocity_gradient, kVelocityGradients>("velocity_gradient", "`elastoplastic` only", "",
              "The velocity gradient that advances the stress. `kernel`: sum_j V_j (v_j - v_i) (x) grad W_ij, about 1% low for a linear field on a lattice (0.992 in 2-D at h = sqrt(2) dp, 0.997 in 3-D at sqrt(3) dp), at any dp. `corrected`: times M^-1 (M = sum_j V_j r_ji (x) grad W_ij, Bonet & Lok 1999), exact for a linear field; 9 flops a neighbour, no field ([rheology.md](rheology.md#elastoplastic-granular-material))")),
  };
  return keys;
}

}  // namespace sekiryu::scene_io
