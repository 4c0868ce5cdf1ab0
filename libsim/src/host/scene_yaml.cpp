// YAML scene parser. Every reader reports "file:line: key: problem" so a user can fix
// a scene without reading this code; defaults come from the initializers in scene.h.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sekiryu/sim/scene.h"

namespace sekiryu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {  // shortest text that round-trips
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// A node as the user wrote it (flow style), to quote it back in messages.
std::string text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsMap()) return "{...}";
  if (!n.IsSequence()) return "";
  std::string s;
  for (const auto& e : n) s += (s.empty() ? "" : ", ") + text(e);
  return "[" + s + "]";
}
std::string show(const YAML::Node& n) { return n.IsNull() ? "nothing" : "'" + text(n) + "'"; }

int line_of(const YAML::Node& n, int fallback) {
  return n.IsDefined() && !n.Mark().is_null() ? n.Mark().line + 1 : fallback;
}

// A value at a full dotted key; knows how to complain about itself.
struct Field {
  std::string_view file;
  std::string key;   // e.g. "boundaries[2].layers"; empty for the document itself
  YAML::Node node;   // undefined when the key is absent
  int line;          // of the key or list entry, or of the enclosing mapping when absent
  bool present() const { return node.IsDefined(); }
  std::string where() const { return std::string(file) + ":" + std::to_string(line); }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where() + ": " + (key.empty() ? "top level" : key) + ": " + what);
  }
};

// A mapping whose keys are checked against the valid set first, so that a typo is an
// error instead of a silently applied default.
class Map {
 public:
  Map(const Field& f, std::initializer_list<std::string_view> keys) : f_(f) {
    if (!f.present() || f.node.IsNull()) return;  // section omitted: all defaults
    if (!f.node.IsMap()) f.fail("expected a mapping of keys, got " + show(f.node));
    std::vector<std::string> seen;
    for (const auto& kv : f.node) {
      const std::string k = text(kv.first);
      const Field kf = at(k, kv.first, line_of(kv.first, f.line));
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string valid;
        for (auto v : keys) valid += (valid.empty() ? "" : ", ") + std::string(v);
        kf.fail("unknown key '" + k + "'; valid keys" + (f.key.empty() ? "" : " of " + f.key) +
                ": " + valid);
      }
      // yaml-cpp keeps duplicates and lookups see only the first one.
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) kf.fail("duplicate key '" + k + "'");
      seen.push_back(k);
    }
  }
  // Lines come from the key: yaml-cpp marks an empty value at the token after it.
  Field operator[](std::string_view k) const {
    if (f_.present() && f_.node.IsMap())
      for (const auto& kv : f_.node)
        if (text(kv.first) == k) return at(k, kv.second, line_of(kv.first, f_.line));
    return at(k, YAML::Node(YAML::NodeType::Undefined), f_.line);
  }
  Field need(std::string_view k) const {
    Field r = (*this)[k];
    if (!r.present()) r.fail("required key is missing");
    return r;
  }

 private:
  Field at(std::string_view k, const YAML::Node& n, int line) const {
    return {f_.file, f_.key.empty() ? std::string(k) : f_.key + "." + std::string(k), n, line};
  }
  Field f_;
};

std::vector<Field> items(const Field& f) {
  std::vector<Field> out;
  if (!f.present() || f.node.IsNull()) return out;
  if (!f.node.IsSequence()) f.fail("expected a list, got " + show(f.node));
  for (const auto& e : f.node) {
    const std::string key = f.key + "[" + std::to_string(out.size()) + "]";
    // An empty entry has no useful mark (yaml-cpp puts it at the next token).
    if (e.IsNull()) f.fail(key + " is empty; expected a mapping of keys");
    out.push_back({f.file, key, e, line_of(e, f.line)});
  }
  return out;
}

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool has(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string str() const {
    if (hi == kInf) return (lo_open ? "> " : ">= ") + num(lo);
    return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
};
constexpr Range kPositive{.lo = 0, .lo_open = true};
constexpr Range kNonNegative{.lo = 0};
constexpr Range kFraction{.lo = 0, .hi = 1, .lo_open = true};  // (0, 1]

// Own number parsing: yaml-cpp's as<int>() reads "010" as octal and accepts ".inf".
template <class T>
bool parse(const YAML::Node& n, T& v) {
  if (!n.IsScalar()) return false;
  std::string_view s = n.Scalar();
  if (s.size() > 1 && s[0] == '+' && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))
    s.remove_prefix(1);  // from_chars rejects a leading '+'
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return false;
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(v);
  return true;
}

template <class T>
void read_number(const Field& f, T& out, Range r, const char* kind) {
  if (!f.present()) return;
  T v{};
  if (!parse(f.node, v)) f.fail(std::string("expected ") + kind + ", got " + show(f.node));
  if (!r.has(static_cast<double>(v))) f.fail(text(f.node) + " is out of range; allowed: " + r.str());
  out = v;
}
void read(const Field& f, double& out, Range r = {}) { read_number(f, out, r, "a number"); }
void read(const Field& f, int& out, Range r) { read_number(f, out, r, "an integer"); }

void read(const Field& f, bool& out) {
  if (!f.present()) return;
  const std::string s = f.node.IsScalar() ? f.node.Scalar() : "";
  if (s == "true" || s == "True" || s == "TRUE") out = true;
  else if (s == "false" || s == "False" || s == "FALSE") out = false;
  else f.fail("expected true or false, got " + show(f.node));
}

void read(const Field& f, std::string& out) {
  if (!f.present()) return;
  if (!f.node.IsScalar() || f.node.Scalar().empty())
    f.fail("expected a non-empty string, got " + show(f.node));
  out = f.node.Scalar();
}

// In 2-D (x-z plane) [x, z] is accepted and y is stored as 0. A position's y is ignored so
// that a 3-D scene can be reused; a vector's y must be 0, because dropping e.g. a gravity
// written along -y would silently change the physics.
enum class Y { ignored, must_be_zero };
void read(const Field& f, Vec3d& out, int dim, Y y) {
  if (!f.present()) return;
  std::vector<double> v;
  bool ok = f.node.IsSequence();
  if (ok)
    for (const auto& e : f.node) ok = parse(e, v.emplace_back()) && ok;
  if (!ok || !(v.size() == 3 || (dim == 2 && v.size() == 2)))
    f.fail(std::string(dim == 2 ? "expected a list of 2 numbers [x, z] or 3 numbers [x, y, z]"
                                : "expected a list of 3 numbers [x, y, z]") +
           ", got " + show(f.node));
  if (v.size() == 2) v.insert(v.begin() + 1, 0.0);
  if (dim == 2 && y == Y::must_be_zero && v[1] != 0.0)
    f.fail("in 2-D the model is the x-z plane, so y must be 0, got " + show(f.node));
  out = {v[0], dim == 2 ? 0.0 : v[1], v[2]};
}

template <class T>
struct Name {
  std::string_view name;
  T value;
};
constexpr Name<KernelKind> kKernels[] = {{"wendland", KernelKind::wendland}, {"cubic", KernelKind::cubic}};
constexpr Name<ViscosityKind> kViscosities[] = {{"artificial", ViscosityKind::artificial},
                                                {"laminar", ViscosityKind::laminar},
                                                {"laminar_sps", ViscosityKind::laminar_sps}};
constexpr Name<PairMean> kPairMeans[] = {{"harmonic", PairMean::harmonic},
                                         {"geometric", PairMean::geometric},
                                         {"arithmetic", PairMean::arithmetic}};
constexpr Name<WallVelocity> kWallVelocities[] = {{"own", WallVelocity::own},
                                                  {"extrapolated", WallVelocity::extrapolated}};
constexpr Name<WallPressure> kWallPressures[] = {{"dbc", WallPressure::dbc},
                                                 {"extrapolated", WallPressure::extrapolated}};
constexpr Name<DensityDiffusionKind> kDiffusions[] = {{"none", DensityDiffusionKind::none},
                                                      {"molteni", DensityDiffusionKind::molteni},
                                                      {"fourtakas", DensityDiffusionKind::fourtakas}};
constexpr Name<IntegratorKind> kIntegrators[] = {{"symplectic", IntegratorKind::symplectic},
                                                 {"verlet", IntegratorKind::verlet}};
constexpr Name<BoxFill> kFills[] = {{"surface", BoxFill::surface}, {"solid", BoxFill::solid}};
constexpr Name<bool BoxFaces::*> kFaces[] = {{"xmin", &BoxFaces::xmin}, {"xmax", &BoxFaces::xmax},
                                             {"ymin", &BoxFaces::ymin}, {"ymax", &BoxFaces::ymax},
                                             {"zmin", &BoxFaces::zmin}, {"zmax", &BoxFaces::zmax}};
constexpr Name<VelocityGradient> kVelocityGradients[] = {{"kernel", VelocityGradient::kernel},
                                                        {"corrected", VelocityGradient::corrected}};
constexpr Name<RheologyKind> kRheologies[] = {{"newtonian", RheologyKind::newtonian},
                                              {"bingham", RheologyKind::bingham},
                                              {"cross", RheologyKind::cross},
                                              {"herschel_bulkley", RheologyKind::herschel_bulkley},
                                              {"hbp", RheologyKind::hbp},
                                              {"elastoplastic", RheologyKind::elastoplastic}};
constexpr Name<YieldKind> kYields[] = {{"constant", YieldKind::constant},
                                       {"mohr_coulomb", YieldKind::mohr_coulomb},
                                       {"drucker_prager", YieldKind::drucker_prager}};
constexpr Name<int> kAxes[] = {{"x", 0}, {"y", 1}, {"z", 2}};

template <class T, std::size_t N>
T pick(const Field& f, const YAML::Node& n, const Name<T> (&names)[N]) {
  if (n.IsScalar())
    for (const auto& e : names)
      if (n.Scalar() == e.name) return e.value;
  std::string valid;
  for (const auto& e : names) valid += (valid.empty() ? "" : ", ") + std::string(e.name);
  f.fail("unknown name " + show(n) + "; valid names: " + valid);
}
template <class T, std::size_t N>
void read(const Field& f, T& out, const Name<T> (&names)[N]) {
  if (f.present()) out = pick(f, f.node, names);
}
template <class T, std::size_t N>
std::vector<T> read_names(const Field& f, const Name<T> (&names)[N]) {
  if (!f.node.IsSequence()) f.fail("expected a list of names, got " + show(f.node));
  std::vector<T> out;
  for (const auto& e : f.node) out.push_back(pick(f, e, names));
  return out;
}

// min < max on the axes in use (x and z in 2-D).
void read_box(const Map& m, Vec3d& min, Vec3d& max, int dim) {
  const Field fmin = m.need("min");  // separate statements: argument order is unspecified
  const Field fmax = m.need("max");
  read(fmin, min, dim, Y::ignored);
  read(fmax, max, dim, Y::ignored);
  for (int k = 0; k < 3; ++k)
    if (!(dim == 2 && k == 1) && !(component(min, k) < component(max, k)))
      fmax.fail(std::string(1, "xyz"[k]) + " = " + num(component(max, k)) + " must be greater than min " +
                "xyz"[k] + " = " + num(component(min, k)) + " (got " + show(fmax.node) + ")");
}

void read_materials(const Field& list, SceneConfig& s) {
  for (const Field& item : items(list)) {
    const Map m(item, {"name", "rho0", "rheology", "mu", "mu_inf", "n", "m", "mu_max", "yield", "tau_y",
                       "cohesion", "phi", "erodible", "porosity", "water_content", "saturated",
                       "pore_fluid_rho0", "deposit_speed", "shear_modulus", "phi_2", "i0",
                       "grain_diameter", "grain_density", "velocity_gradient"});
    if (s.materials.size() == size_t(kMaxMaterials))
      item.fail("at most " + std::to_string(kMaxMaterials) + " materials");
    Material& mat = s.materials.emplace_back();
    mat.line = item.where();
    const Field name = m.need("name");
    read(name, mat.name);
    for (std::size_t j = 0; j + 1 < s.materials.size(); ++j)
      if (s.materials[j].name == mat.name)
        name.fail("duplicate material name " + show(name.node) + ", already used by materials[" +
                  std::to_string(j) + "]");
    read(m["rho0"], mat.rho0, kPositive);
    read(m["rheology"], mat.rheology, kRheologies);
    read(m["mu"], mat.mu, kNonNegative);
    read(m["mu_inf"], mat.mu_inf, kNonNegative);
    read(m["n"], mat.n, {.lo = 0.1, .hi = 3.0});
    read(m["m"], mat.m, kPositive);
    read(m["mu_max"], mat.mu_max, kNonNegative);
    read(m["yield"], mat.yield, kYields);
    read(m["tau_y"], mat.tau_y, kNonNegative);
    read(m["cohesion"], mat.cohesion, kNonNegative);
    const Field phi = m["phi"];
    read(phi, mat.phi, {.lo = 0, .hi = 89});
    read(m["erodible"], mat.erodible);
    read(m["porosity"], mat.porosity, {.lo = 0, .hi = 1, .hi_open = true});
    const Field wc = m["water_content"];
    read(wc, mat.water_content, {.lo = 0, .hi = 1});
    read(m["saturated"], mat.saturated);
    read(m["pore_fluid_rho0"], mat.pore_fluid_rho0, kPositive);
    read(m["deposit_speed"], mat.deposit_speed, kNonNegative);
    const Field gmod = m["shear_modulus"];
    read(gmod, mat.shear_modulus, kNonNegative);
    const Field phi2 = m["phi_2"], i0 = m["i0"], dg = m["grain_diameter"], rhos = m["grain_density"];
    read(phi2, mat.phi_2, {.lo = 0, .hi = 89});
    read(i0, mat.i0, kPositive);
    read(dg, mat.grain_diameter, kNonNegative);
    read(rhos, mat.grain_density, kNonNegative);
    const Field vgrad = m["velocity_gradient"];
    read(vgrad, mat.velocity_gradient, kVelocityGradients);
    if (mat.water_content > mat.porosity)
      wc.fail(num(mat.water_content) + " exceeds porosity = " + num(mat.porosity) +
              " (the water fills at most the pores)");
    const bool pressure_yield = mat.yield != YieldKind::constant;
    if (pressure_yield && mat.rheology == RheologyKind::newtonian)
      m["yield"].fail("a pressure-dependent yield needs a yield-stress rheology (bingham, "
                      "herschel_bulkley, hbp or cross), not newtonian");
    if (mat.erodible && mat.rheology == RheologyKind::newtonian)
      m["erodible"].fail("an erodible bed needs a yield-stress rheology, not newtonian");
    if (mat.rheology == RheologyKind::cross && mat.mu_inf > mat.mu)
      m["mu_inf"].fail(num(mat.mu_inf) + " exceeds mu = " + num(mat.mu) +
                       " (Cross: mu is the zero-shear viscosity, mu_inf the high-shear one)");
    if (mat.rheology != RheologyKind::newtonian && mat.yield == YieldKind::constant && mat.tau_y == 0 &&
        mat.rheology != RheologyKind::herschel_bulkley && mat.rheology != RheologyKind::hbp &&
        mat.rheology != RheologyKind::cross && mat.rheology != RheologyKind::elastoplastic)
      m["tau_y"].fail("bingham needs tau_y > 0 (use newtonian for a plain viscous fluid)");
    if (mat.deposit_speed > 0 && mat.rheology == RheologyKind::newtonian)
      m["deposit_speed"].fail("deposition needs a yield-stress rheology (a newtonian fluid never comes to rest "
                              "on a slope), not newtonian");
    const bool ep = mat.rheology == RheologyKind::elastoplastic;
    if (vgrad.present() && !ep)
      vgrad.fail("velocity_gradient is for rheology: elastoplastic only (it sets how the stress reads the flow)");
    if (gmod.present() && !ep)
      gmod.fail("shear_modulus is for rheology: elastoplastic only (this material's rheology is viscous)");
    if (ep && mat.erodible)
      m["erodible"].fail("an elastoplastic material carries its own stress and needs no hold; "
                         "erodible is for the viscoplastic laws (bingham, herschel_bulkley, hbp, cross)");
    if (ep && mat.deposit_speed > 0)
      m["deposit_speed"].fail("an elastoplastic material comes to rest by itself; deposit_speed is for the "
                              "viscoplastic laws");
    if (phi2.present()) {  // mu(I): a rate-dependent friction on an elastoplastic pressure yield
      if (!ep || !pressure_yield)
        phi2.fail("phi_2 (mu(I) friction) needs rheology: elastoplastic with yield: mohr_coulomb or drucker_prager");
      if (!(mat.phi_2 > mat.phi))
        phi2.fail(num(mat.phi_2) + " must exceed phi = " + num(mat.phi) + " (the friction rises with the inertial number)");
      if (!(mat.grain_diameter > 0))
        (dg.present() ? dg : phi2).fail("phi_2 needs grain_diameter > 0 (the d of the inertial number)");
    } else {
      for (const Field& f : {i0, dg, rhos})
        if (f.present()) f.fail("is a mu(I) parameter and needs phi_2 (the friction angle at high inertial number)");
    }
    if (ep && mat.yield == YieldKind::constant && mat.tau_y == 0)
      m["tau_y"].fail("elastoplastic needs a yield stress: tau_y > 0, or yield: mohr_coulomb / drucker_prager");
    if (mat.saturated && mat.pore_fluid_rho0 >= mat.rho0)
      m["pore_fluid_rho0"].fail(num(mat.pore_fluid_rho0) + " must be below rho0 = " + num(mat.rho0) +
                                " of the saturated mixture");
  }
}

// A box's material by name; without materials the key is refused, with them it defaults to
// the first.
int material_index(const Field& f, const SceneConfig& s, std::string& name) {
  if (!f.present()) return 0;
  read(f, name);
  if (s.materials.empty()) f.fail("no materials are defined; add a materials list to use " + show(f.node));
  for (std::size_t j = 0; j < s.materials.size(); ++j)
    if (s.materials[j].name == name) return int(j);
  std::string known;
  for (const Material& m : s.materials) known += (known.empty() ? "" : ", ") + m.name;
  f.fail("unknown material " + show(f.node) + "; defined: " + known);
}

SceneConfig build(const Field& top) {
  SceneConfig s;
  s.file = top.file;
  const Map root(top, {"name", "dimension", "dp", "gravity", "time", "kernel", "eos", "viscosity", "walls",
                       "density_diffusion", "integrator", "neighbours", "domain", "output", "fluid",
                       "boundaries", "motions", "materials", "particles", "georef",
                       // read by libpost (post::load_gauges), not by the solver
                       "gauges"});
  read(root["name"], s.name);
  read(root["dimension"], s.dimension, {.lo = 2, .hi = 3});
  const int dim = s.dimension;
  read(root.need("dp"), s.dp, kPositive);
  read(root["gravity"], s.gravity, dim, Y::must_be_zero);
  read(Map(root["time"], {"end"}).need("end"), s.t_end, kPositive);

  const Map kernel(root["kernel"], {"type", "h_over_dp"});
  read(kernel["type"], s.kernel.kind, kKernels);
  const Field hod = kernel["h_over_dp"];
  read(hod, s.kernel.h_over_dp);
  if (const double h = s.kernel.h_over_dp; h != 0.0 && !(h >= 0.5 && h <= 4.0))
    hod.fail(text(hod.node) + " is out of range; allowed: 0 (default) or [0.5, 4]");

  const Map eos(root["eos"], {"rho0", "gamma", "c0", "zeta", "h_ref"});
  read(eos["rho0"], s.eos.rho0, kPositive);
  read(eos["gamma"], s.eos.gamma, {.lo = 1});
  read(eos["c0"], s.eos.c0, kNonNegative);
  read(eos["zeta"], s.eos.zeta, kPositive);
  read(eos["h_ref"], s.eos.h_ref, kNonNegative);

  const Map walls(root["walls"], {"pressure"});
  read(walls["pressure"], s.walls.pressure, kWallPressures);

  const Map visc(root["viscosity"], {"model", "alpha", "nu", "cs", "ci", "boundary", "pair_mean", "wall_velocity", "renormalise"});
  read(visc["model"], s.viscosity.kind, kViscosities);
  read(visc["alpha"], s.viscosity.alpha, kNonNegative);
  const Field nu = visc["nu"];
  read(nu, s.viscosity.nu, kNonNegative);
  read(visc["cs"], s.viscosity.cs, kNonNegative);
  read(visc["ci"], s.viscosity.ci, kNonNegative);
  read(visc["boundary"], s.viscosity.boundary);
  read(visc["pair_mean"], s.viscosity.pair_mean, kPairMeans);
  read(visc["wall_velocity"], s.viscosity.wall_velocity, kWallVelocities);
  read(visc["renormalise"], s.viscosity.renormalise);
  if (s.viscosity.kind != ViscosityKind::artificial && !(s.viscosity.nu > 0.0))
    nu.fail(text(nu.node) + " is out of range for model " + show(visc["model"].node) +
            "; allowed: > 0");

  const Map dd(root["density_diffusion"], {"model", "delta"});
  read(dd["model"], s.density_diffusion.kind, kDiffusions);
  read(dd["delta"], s.density_diffusion.delta, {.lo = 0, .hi = 1});

  const Map nb(root["neighbours"], {"cells_per_support"});
  read(nb["cells_per_support"], s.neighbours.cells_per_support, {.lo = 1, .hi = 3});

  const Map integ(root["integrator"], {"scheme", "verlet_ns", "cfl", "viscous_dt_coef", "dt_fixed", "dt_min"});
  read(integ["scheme"], s.integrator.kind, kIntegrators);
  read(integ["verlet_ns"], s.integrator.verlet_ns, {.lo = 1});
  read(integ["cfl"], s.integrator.cfl, kFraction);
  read(integ["viscous_dt_coef"], s.integrator.viscous_dt_coef, kFraction);
  read(integ["dt_fixed"], s.integrator.dt_fixed, kNonNegative);
  read(integ["dt_min"], s.integrator.dt_min, kPositive);

  const Map domain(root["domain"], {"min", "max", "periodic"});
  if (const Field dmin = domain["min"], dmax = domain["max"]; dmin.present() != dmax.present())
    (dmin.present() ? dmin : dmax).fail("domain.min and domain.max must be given together");
  else if (dmin.present()) {
    Vec3d lo{}, hi{};
    read_box(domain, lo, hi, dim);
    s.domain.min = lo;
    s.domain.max = hi;
  }
  if (const Field per = domain["periodic"]; per.present())
    for (const int k : read_names(per, kAxes)) {
      if (dim == 2 && k == 1) per.fail("in 2-D the model is the x-z plane, so y cannot be periodic");
      s.domain.periodic[k] = true;
    }

  const Map output(root["output"], {"every", "vtk"});
  read(output["every"], s.output.every, kNonNegative);
  read(output["vtk"], s.output.vtk);

  if (const Field pf = root["particles"]; pf.present()) {
    read(pf, s.particles_file);
    const std::filesystem::path rel(s.particles_file);
    if (rel.is_relative() && !top.file.empty())
      s.particles_file = (std::filesystem::path(top.file).parent_path() / rel).lexically_normal().string();
  }
  if (const Field gr = root["georef"]; gr.present()) {
    const Map g(gr, {"crs", "geotransform"});
    read(g.need("crs"), s.georef.crs);
    const Field gt = g.need("geotransform");
    if (!gt.node.IsSequence() || gt.node.size() != 6) gt.fail("expected a list of 6 numbers, got " + show(gt.node));
    for (std::size_t k = 0; k < 6; ++k)
      read(Field{gt.file, gt.key + "[" + std::to_string(k) + "]", gt.node[k], gt.line}, s.georef.geotransform[k], Range{});
    s.georef.present = true;
  }

  read_materials(root["materials"], s);
  if (!s.materials.empty() && s.viscosity.kind == ViscosityKind::laminar_sps)
    visc["model"].fail("laminar_sps cannot be combined with materials (the rheology sets the "
                       "viscous stress); use laminar (rheology only) or artificial (rheology plus "
                       "artificial viscosity alpha)");

  const bool from_file = !s.particles_file.empty();
  const Field fluid = from_file ? root["fluid"] : root.need("fluid");
  if (from_file && (fluid.present() || root["boundaries"].present()))
    root["particles"].fail("a scene takes its particles either from a file or from fluid/boundaries boxes, not both");
  for (const Field& item : items(fluid)) {
    const Map m(item, {"min", "max", "velocity", "hydrostatic", "material"});
    FluidBox& b = s.fluid.emplace_back();
    b.line = item.where();
    read_box(m, b.min, b.max, dim);
    b.material_index = material_index(m["material"], s, b.material);
    read(m["velocity"], b.velocity, dim, Y::must_be_zero);
    read(m["hydrostatic"], b.hydrostatic);
  }
  if (s.fluid.empty() && !from_file) fluid.fail("at least one fluid box is required, got " + show(fluid.node));

  // Motions first, so that boundaries can refer to them.
  for (const Field& item : items(root["motions"])) {
    const Map m(item, {"name", "velocity", "start", "end"});
    Motion& mo = s.motions.emplace_back();
    const Field name = m.need("name");
    read(name, mo.name);
    for (std::size_t j = 0; j + 1 < s.motions.size(); ++j)
      if (s.motions[j].name == mo.name)
        name.fail("duplicate motion name " + show(name.node) + ", already used by motions[" +
                  std::to_string(j) + "]");
    read(m["velocity"], mo.velocity, dim, Y::must_be_zero);
    const Field start = m["start"], end = m["end"];
    read(start, mo.t_start);
    read(end, mo.t_end);
    if (!(mo.t_end > mo.t_start))
      (end.present() ? end : start).fail("end = " + num(mo.t_end) + " must be greater than start = " +
                                         num(mo.t_start));
  }

  for (const Field& item : items(root["boundaries"])) {
    const Map m(item, {"min", "max", "fill", "faces", "layers", "motion"});
    BoundaryBox& b = s.boundaries.emplace_back();
    b.line = item.where();
    read_box(m, b.min, b.max, dim);
    read(m["fill"], b.fill, kFills);
    if (const Field faces = m["faces"]; faces.present()) {
      b.faces = {false, false, false, false, false, false};
      for (const auto face : read_names(faces, kFaces)) b.faces.*face = true;
    }
    read(m["layers"], b.layers, {.lo = 1, .hi = 10});
    const Field motion = m["motion"];
    read(motion, b.motion);
    if (motion.present() && std::none_of(s.motions.begin(), s.motions.end(),
                                         [&](const Motion& mo) { return mo.name == b.motion; })) {
      std::string known;
      for (const Motion& mo : s.motions) known += (known.empty() ? "" : ", ") + mo.name;
      motion.fail("no motion named " + show(motion.node) + " in motions; defined: " +
                  (known.empty() ? "(none)" : known));
    }
  }
  return s;
}

}  // namespace

SceneConfig parse_scene(const std::string& yaml_text, const std::string& name_for_messages) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 1 : e.mark.line + 1;
    std::string msg = name_for_messages + ":" + std::to_string(line) + ": YAML syntax error: " + e.msg;
    if (!e.mark.is_null()) msg += " (column " + std::to_string(e.mark.column + 1) + ")";
    // Quote the offending line: the mark alone is hard to find in a long scene.
    std::istringstream in(yaml_text);
    std::string src;
    for (int i = 0; i < line && std::getline(in, src);) ++i;
    if (in) msg += ", at: " + src;
    throw InputError(msg);
  }
  SceneConfig s = build(Field{name_for_messages, "", root, line_of(root, 1)});
  s.text = yaml_text;
  return s;
}

namespace {
template <class T, std::size_t N>
const char* name_in(const Name<T> (&names)[N], T v) {
  for (const auto& e : names)
    if (e.value == v) return e.name.data();
  return "unknown";
}
}  // namespace

const char* name_of(KernelKind k) { return name_in(kKernels, k); }
const char* name_of(RheologyKind r) { return name_in(kRheologies, r); }

SceneConfig load_scene(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": scene file not found");
  // ifstream opens a directory without complaint and then reads nothing.
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": scene path is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file (permissions?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": error while reading scene file");
  return parse_scene(text.str(), path);
}

}  // namespace sekiryu
