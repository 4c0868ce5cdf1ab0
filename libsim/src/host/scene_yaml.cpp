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
#include <unordered_map>
#include <vector>

#include "sekiryu/sim/scene.h"
#include "scene_schema.h"
#include "yaml_fields.h"

namespace sekiryu {
namespace {
using namespace scene_io;

void read_materials(const Field& list, SceneConfig& s) {
  for (const Field& item : items(list)) {
    const Map m(item, key_names(material_keys()));
    if (s.materials.size() == size_t(kMaxMaterials))
      item.fail("at most " + std::to_string(kMaxMaterials) + " materials");
    Material& mat = s.materials.emplace_back();
    mat.line = item.where();
    const Field name = m.need("name");
    read_name(name, mat.name);
    for (std::size_t j = 0; j + 1 < s.materials.size(); ++j)
      if (s.materials[j].name == mat.name)
        name.fail("duplicate material name " + show(name.node) + ", already used by materials[" +
                  std::to_string(j) + "]");
    read_keys(m, material_keys(), mat, s.dimension);
    const Field wc = m["water_content"], gmod = m["shear_modulus"], vgrad = m["velocity_gradient"];
    const Field phi2 = m["phi_2"], i0 = m["i0"], dg = m["grain_diameter"], rhos = m["grain_density"];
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
    if (mat.pore_pressure != PoreForm::off) {
      const Field pp = m["pore_pressure"], hk = m["hydraulic_conductivity"], kp = m["permeability"];
      if (mat.rheology == RheologyKind::newtonian)
        pp.fail("pore pressure acts through the yield stress p' = p - p_w and needs a yield-stress rheology, not newtonian");
      if (mat.yield == YieldKind::constant)
        pp.fail("pore pressure acts through p' = p - p_w and needs yield: mohr_coulomb or drucker_prager (a constant yield stress does not read it)");
      if (mat.saturated)
        m["saturated"].fail("the transported pore pressure (pore_pressure) replaces the saturated estimate of 3.16: set one of them");
      if (!(mat.porosity > 0)) (m["porosity"].present() ? m["porosity"] : pp).fail("pore_pressure needs porosity > 0");
      if (!(mat.water_content > 0)) (wc.present() ? wc : pp).fail("pore_pressure needs water_content > 0 (the pore water that carries it)");
      if (const Field fv = m["pore_fluid_viscosity"]; fv.present() && !kp.present())
        fv.fail("pore_fluid_viscosity converts a permeability (m2) to a conductivity; it needs permeability");
      if (hk.present() && kp.present()) kp.fail("give hydraulic_conductivity (m/s) or permeability (m2), not both");
      if (!(mat.hydraulic_conductivity > 0) && !(mat.permeability > 0))
        (hk.present() ? hk : kp.present() ? kp : pp).fail("pore_pressure needs hydraulic_conductivity > 0 (m/s) or permeability > 0 (m2)");
      if (mat.pore_fluid_rho0 >= mat.rho0)
        (m["pore_fluid_rho0"].present() ? m["pore_fluid_rho0"] : pp)
            .fail("pore_fluid_rho0 = " + num(mat.pore_fluid_rho0) + " must be below rho0 = " + num(mat.rho0) +
                  " (the water is part of the mixture; at or above it p' starts at or below 0)");
    } else {
      for (const char* k : {"hydraulic_conductivity", "permeability", "pore_fluid_viscosity", "water_bulk_modulus", "air_bulk_modulus",
                            "pore_pressure_start"})
        if (const Field f = m[k]; f.present()) f.fail("is a pore-pressure parameter and needs pore_pressure: thesis or storage");
    }
    if (mat.saturated && mat.pore_fluid_rho0 >= mat.rho0)
      m["pore_fluid_rho0"].fail(num(mat.pore_fluid_rho0) + " must be below rho0 = " + num(mat.rho0) +
                                " of the saturated mixture");
  }
}

void read_gauges(const Field& list, int dim, std::vector<GaugeConfig>& out) {
  if (list.present() && list.node.IsSequence() && list.node.size() > kMaxGauges)
    list.fail(std::to_string(list.node.size()) + " gauges, more than the limit of " + std::to_string(kMaxGauges));
  std::unordered_map<std::string, size_t> index;  // name -> first use: unique names in linear time
  for (const Field& item : items(list)) {
    const Map m(item, key_names(gauge_keys()));
    GaugeConfig& g = out.emplace_back();
    g.line = item.where();
    const Field name = m.need("name");
    read_name(name, g.name);
    if (g.name.empty()) name.fail("a gauge needs a non-empty name (it names the file gauges_<name>.csv)");
    if (g.name.find_first_of("/\\") != std::string::npos)
      name.fail(show(name.node) + " holds a path separator (the name is a file name part: gauges_<name>.csv)");
    if (const auto [at, fresh] = index.emplace(g.name, out.size() - 1); !fresh)
      name.fail("duplicate gauge name " + show(name.node) + ", already used by gauges[" + std::to_string(at->second) + "]");
    read(m.need("type"), g.type, kGaugeKinds);
    const std::string type = name_in(kGaugeKinds, g.type);
    auto refuse = [&](std::string_view k, const char* types) {
      if (const Field f = m[k]; f.present()) f.fail("is for " + std::string(types) + " gauges, not for a " + type + " gauge");
    };
    auto need = [&](std::string_view k) {
      const Field f = m[k];
      if (!f.present()) f.fail("required for a " + type + " gauge");
      return f;
    };
    auto read_normal = [&] {
      const Field f = need("normal");
      read(f, g.normal, dim, Y::must_be_zero);
      if (!(norm2(g.normal) > 0)) f.fail("a zero normal has no direction, got " + show(f.node));
    };
    if (g.type == GaugeKind::point) {
      refuse("point", "section");
      for (const char* k : {"normal", "min", "max"}) refuse(k, "wall and section");
      read(need("position"), g.position, dim, Y::ignored);
      continue;
    }
    refuse("position", "point");
    if (g.type == GaugeKind::wall) {
      refuse("point", "section");
      g.min.emplace();
      g.max.emplace();
      read(need("min"), *g.min, dim, Y::ignored);
      read(need("max"), *g.max, dim, Y::ignored);
    } else {
      read(need("point"), g.point, dim, Y::ignored);
      if (const Field f = m["min"]; f.present()) read(f, g.min.emplace(), dim, Y::ignored);
      if (const Field f = m["max"]; f.present()) read(f, g.max.emplace(), dim, Y::ignored);
    }
    read_normal();
    if (g.min && g.max)
      for (int k = 0; k < 3; ++k)
        if (!(dim == 2 && k == 1) && component(*g.min, k) > component(*g.max, k))
          m["max"].fail(std::string(1, "xyz"[k]) + " = " + num(component(*g.max, k)) + " is below min " + "xyz"[k] +
                        " = " + num(component(*g.min, k)));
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

// [x, y]: a point or a direction in plan. In 2-D (the x-z plane) y must be 0.
Vec3d read_xy(const Field& f, int dim) {
  std::vector<double> v;
  bool ok = f.node.IsSequence();
  if (ok)
    for (const auto& e : f.node) ok = parse(e, v.emplace_back()) && ok;
  if (!ok || v.size() != 2) f.fail("expected a list of 2 numbers [x, y], got " + show(f.node));
  if (dim == 2 && v[1] != 0.0) f.fail("in 2-D the model is the x-z plane, so y must be 0, got " + show(f.node));
  return {v[0], v[1], 0.0};
}

void read_inlets(const Field& list, SceneConfig& s) {
  const int dim = s.dimension;
  for (const Field& item : items(list)) {
    const Map m(item, key_names(inlet_keys()));
    Inlet& in = s.inlets.emplace_back();
    in.line = item.where();
    const Field name = m.need("name");
    read_name(name, in.name);
    for (std::size_t j = 0; j + 1 < s.inlets.size(); ++j)
      if (s.inlets[j].name == in.name)
        name.fail("duplicate inlet name " + show(name.node) + ", already used by inlets[" + std::to_string(j) + "]");
    read_keys(m, inlet_keys(), in, dim);
    in.material_index = material_index(m["material"], s, in.material);
    in.from = read_xy(m.need("from"), dim);
    const Field to = m["to"];
    if (dim == 3) {
      in.to = read_xy(m.need("to"), dim);
      if (norm2(in.to - in.from) == 0) to.fail("the section has no width: to = from = " + show(to.node));
    } else {
      in.to = to.present() ? read_xy(to, dim) : in.from;
      if (in.to.x != in.from.x) to.fail("in 2-D the section is the vertical at from's x; omit to (or repeat from)");
    }
    if (const Field dir = m["direction"]; dir.present()) {
      in.direction = read_xy(dir, dim);
      if (!(norm2(in.direction) > 0)) dir.fail("a zero direction has none, got " + show(dir.node));
      const Vec3d w = in.to - in.from;
      if (dim == 3 && std::abs(w.x * in.direction.y - w.y * in.direction.x) < 1e-3 * std::sqrt(norm2(w) * norm2(in.direction)))
        dir.fail(show(dir.node) + " runs along the section from -> to; the inflow must cross it");
    }
    const Field hg = m.need("hydrograph");
    if (!hg.node.IsSequence() || hg.node.size() == 0) hg.fail("expected a list of [t, Q] points, got " + show(hg.node));
    for (std::size_t k = 0; k < hg.node.size(); ++k) {
      const Field pt{hg.file, hg.key + "[" + std::to_string(k) + "]", hg.node[k], line_of(hg.node[k], hg.line)};
      std::array<double, 2> v{};
      bool ok = pt.node.IsSequence() && pt.node.size() == 2 && parse(pt.node[0], v[0]) && parse(pt.node[1], v[1]);
      if (!ok) pt.fail("expected [t, Q] (two numbers: s, m3/s), got " + show(pt.node));
      if (v[0] < 0) pt.fail("t = " + num(v[0]) + " s is negative");
      if (v[1] < 0) pt.fail("Q = " + num(v[1]) + " is negative (an inlet only feeds)");
      if (!in.hydrograph.empty() && !(v[0] > in.hydrograph.back()[0]))
        pt.fail("t = " + num(v[0]) + " s does not follow the previous point's " + num(in.hydrograph.back()[0]) + " s");
      in.hydrograph.push_back(v);
    }
  }
  if (s.inlets.size() + s.motions.size() > 16)
    list.fail("motions and inlets share 16 slots: " + std::to_string(s.motions.size()) + " motions and " +
              std::to_string(s.inlets.size()) + " inlets");
}

SceneConfig build(const Field& top) {
  SceneConfig s;
  s.file = top.file;
  const Map root(top, key_names(top_keys()));
  // The dimension first: vectors read by the 2-D rules ([x, z], y = 0) in a 2-D scene.
  read(root["dimension"], s.dimension, {.lo = 2, .hi = 3});
  const int dim = s.dimension;
  read_keys(root, top_keys(), s, dim);
  check_name_length(root["name"], s.name);
  read_keys(Map(root["time"], key_names(time_keys())), time_keys(), s, dim);

  const Map kernel(root["kernel"], key_names(kernel_keys()));
  read_keys(kernel, kernel_keys(), s.kernel, dim);
  const Field hod = kernel["h_over_dp"];
  read(hod, s.kernel.h_over_dp);
  if (const double h = s.kernel.h_over_dp; h != 0.0 && !(h >= 0.5 && h <= 4.0))
    hod.fail(text(hod.node) + " is out of range; allowed: 0 (default) or [0.5, 4]");

  read_keys(Map(root["eos"], key_names(eos_keys())), eos_keys(), s.eos, dim);
  read_keys(Map(root["walls"], key_names(walls_keys())), walls_keys(), s.walls, dim);
  read_keys(Map(root["pore_water"], key_names(pore_water_keys())), pore_water_keys(), s.pore_water, dim);

  const Map visc(root["viscosity"], key_names(viscosity_keys()));
  read_keys(visc, viscosity_keys(), s.viscosity, dim);
  const Field nu = visc["nu"];
  if (s.viscosity.kind != ViscosityKind::artificial && !(s.viscosity.nu > 0.0))
    nu.fail(text(nu.node) + " is out of range for model " + show(visc["model"].node) +
            "; allowed: > 0");

  read_keys(Map(root["density_diffusion"], key_names(density_diffusion_keys())), density_diffusion_keys(),
            s.density_diffusion, dim);
  read_keys(Map(root["neighbours"], key_names(neighbours_keys())), neighbours_keys(), s.neighbours, dim);
  read_keys(Map(root["integrator"], key_names(integrator_keys())), integrator_keys(), s.integrator, dim);

  const Map domain(root["domain"], key_names(domain_keys()));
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
  if (const Field out = domain["outflow"]; out.present()) {
    bool all = false;
    for (const int k : read_names(out, kDomainFaces)) {
      if (k == 6) all = true;
      else s.domain.outflow[size_t(k)] = true;
    }
    for (int a = 0; a < 3; ++a)
      if (s.domain.periodic[size_t(a)] && (s.domain.outflow[size_t(2 * a)] || s.domain.outflow[size_t(2 * a + 1)]))
        out.fail(std::string("axis ") + "xyz"[a] + " is periodic: its faces have no outflow");
    // `all`: every face of an axis that is not periodic.
    if (all)
      for (int a = 0; a < 3; ++a)
        if (!s.domain.periodic[size_t(a)]) s.domain.outflow[size_t(2 * a)] = s.domain.outflow[size_t(2 * a + 1)] = true;
  }
  if (const Field tf = domain["terrain_outflow"]; tf.present()) read(tf, s.domain.terrain_outflow);

  read_keys(Map(root["output"], key_names(output_keys())), output_keys(), s.output, dim);

  if (const Field pf = root["particles"]; pf.present()) {
    read(pf, s.particles_file);
    const std::filesystem::path rel(s.particles_file);
    if (rel.is_relative() && !top.file.empty())
      s.particles_file = (std::filesystem::path(top.file).parent_path() / rel).lexically_normal().string();
  }
  if (const Field gr = root["georef"]; gr.present()) {
    const Map g(gr, key_names(georef_keys()));
    read(g.need("crs"), s.georef.crs);
    const Field gt = g.need("geotransform");
    if (!gt.node.IsSequence() || gt.node.size() != 6) gt.fail("expected a list of 6 numbers, got " + show(gt.node));
    for (std::size_t k = 0; k < 6; ++k)
      read(Field{gt.file, gt.key + "[" + std::to_string(k) + "]", gt.node[k], gt.line}, s.georef.geotransform[k], Range{});
    s.georef.present = true;
  }

  read_materials(root["materials"], s);
  if (const Field pw = root["pore_water"]; pw.present() && !s.has_pore_pressure())
    pw.fail("solves the transported pore pressure, which no material has (set materials[i].pore_pressure)");
  if (s.viscosity.implicit) {
    const Field imp = visc["implicit"];
    if (s.materials.empty())
      imp.fail("needs materials: the implicit step solves the rheology's viscous term (a scene without "
               "materials has its viscous dt limit from viscosity.nu)");
    if (s.integrator.kind != IntegratorKind::symplectic)
      imp.fail("needs integrator.scheme: symplectic (the solve follows the corrector's full step; Verlet's "
               "two-level update has none)");
    if (s.viscosity.renormalise)
      imp.fail("cannot be combined with viscosity.renormalise: its per-particle scaling would make the "
               "system the solve needs unsymmetric");
  }
  if (!s.materials.empty() && s.viscosity.kind == ViscosityKind::laminar_sps)
    visc["model"].fail("laminar_sps cannot be combined with materials (the rheology sets the "
                       "viscous stress); use laminar (rheology only) or artificial (rheology plus "
                       "artificial viscosity alpha)");

  const bool from_file = !s.particles_file.empty();
  const bool fed = root["inlets"].present();  // an inlet-fed scene may start without fluid
  const Field fluid = from_file || fed ? root["fluid"] : root.need("fluid");
  if (from_file && (fluid.present() || root["boundaries"].present()))
    root["particles"].fail("a scene takes its particles either from a file or from fluid/boundaries boxes, not both");
  for (const Field& item : items(fluid)) {
    const Map m(item, key_names(fluid_keys()));
    FluidBox& b = s.fluid.emplace_back();
    b.line = item.where();
    read_box(m, b.min, b.max, dim);
    b.material_index = material_index(m["material"], s, b.material);
    read_keys(m, fluid_keys(), b, dim);
  }
  if (s.fluid.empty() && !from_file && !fed) fluid.fail("at least one fluid box is required, got " + show(fluid.node));

  // Motions first, so that boundaries can refer to them.
  for (const Field& item : items(root["motions"])) {
    const Map m(item, key_names(motion_keys()));
    if (s.motions.size() == 16) item.fail("motions and inlets share 16 slots: more than 16 motions");
    Motion& mo = s.motions.emplace_back();
    const Field name = m.need("name");
    read_name(name, mo.name);
    for (std::size_t j = 0; j + 1 < s.motions.size(); ++j)
      if (s.motions[j].name == mo.name)
        name.fail("duplicate motion name " + show(name.node) + ", already used by motions[" +
                  std::to_string(j) + "]");
    read_keys(m, motion_keys(), mo, dim);
    const Field start = m["start"], end = m["end"];
    if (!(mo.t_end > mo.t_start))
      (end.present() ? end : start).fail("end = " + num(mo.t_end) + " must be greater than start = " +
                                         num(mo.t_start));
  }

  for (const Field& item : items(root["boundaries"])) {
    const Map m(item, key_names(boundary_keys()));
    BoundaryBox& b = s.boundaries.emplace_back();
    b.line = item.where();
    read_box(m, b.min, b.max, dim);
    read_keys(m, boundary_keys(), b, dim);
    if (const Field faces = m["faces"]; faces.present()) {
      b.faces = {false, false, false, false, false, false};
      for (const auto face : read_names(faces, kFaces)) b.faces.*face = true;
    }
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
  read_gauges(root["gauges"], dim, s.gauges);
  read_inlets(root["inlets"], s);
  return s;
}

}  // namespace

namespace {
YAML::Node load_yaml(const std::string& yaml_text, const std::string& name_for_messages) {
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
  return root;
}
}  // namespace

SceneConfig parse_scene(const std::string& yaml_text, const std::string& name_for_messages) {
  const YAML::Node root = load_yaml(yaml_text, name_for_messages);
  SceneConfig s = build(Field{name_for_messages, "", root, line_of(root, 1)});
  s.text = yaml_text;
  return s;
}

std::vector<Material> parse_materials(const std::string& yaml_text, const std::string& file) {
  const YAML::Node root = load_yaml(yaml_text, file);
  const Map top(Field{file, "", root, line_of(root, 1)}, {"materials"});
  SceneConfig s;  // the scene's own material reader; materials hold no vector, so no dimension
  read_materials(top["materials"], s);
  return s.materials;
}

std::vector<GaugeConfig> parse_scene_gauges(const std::string& yaml_text, const std::string& file) {
  const YAML::Node root = load_yaml(yaml_text, file);
  const Map top(Field{file, "", root, line_of(root, 1)}, key_names(top_keys()));
  int dim = 3;  // vectors by the scene's rules: [x, z] in 2-D
  read(top["dimension"], dim, {.lo = 2, .hi = 3});
  std::vector<GaugeConfig> gauges;
  read_gauges(top["gauges"], dim, gauges);
  return gauges;
}

const char* name_of(KernelKind k) { return scene_io::name_in(scene_io::kKernels, k); }
const char* name_of(RheologyKind r) { return scene_io::name_in(scene_io::kRheologies, r); }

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
