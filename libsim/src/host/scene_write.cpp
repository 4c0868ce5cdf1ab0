// Scenes written from the schema (scene_schema.h): the YAML writer and the docs tables.
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "scene_schema.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu {
using namespace scene_io;
namespace {

class Writer {
 public:
  explicit Writer(const SceneWriteOptions& o) : o_(o) {}
  std::string str() const { return out_.str(); }

  void comment_lines(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out_ << "#" << (line.empty() ? "" : " ") << line << "\n";
  }
  // `indent` spaces, then "key: value", then the comment for `path` if there is one.
  void line(int indent, const std::string& path, std::string_view key, const std::string& value) {
    out_ << std::string(size_t(indent), ' ') << key << ":" << (value.empty() ? "" : " ") << value;
    if (auto c = comment(path); !c.empty()) out_ << "  # " << c;
    out_ << "\n";
  }
  template <class S>
  void keys(int indent, const std::string& prefix, const std::vector<Key<S>>& keys, const S& s, bool first_dash = false) {
    bool first = true;
    for (const Key<S>& k : keys) {
      if (!k.value || (k.applies && !k.applies(s))) continue;
      const std::string v = k.value(s);
      if (v.empty()) continue;
      const std::string path = prefix.empty() ? std::string(k.name) : prefix + "." + std::string(k.name);
      if (first_dash && first) {
        out_ << std::string(size_t(indent - 2), ' ') << "- ";
        line(0, path, k.name, v);
      } else {
        line(indent, path, k.name, v);
      }
      first = false;
    }
  }
  template <class S>
  void section(std::string_view name, const std::vector<Key<S>>& k, const S& s) {
    line(0, std::string(name), name, "");
    keys(2, std::string(name), k, s);
  }
  template <class S>
  void list(std::string_view name, const std::vector<Key<S>>& k, const std::vector<S>& items) {
    if (items.empty()) return;
    line(0, std::string(name), name, "");
    for (size_t i = 0; i < items.size(); ++i) keys(4, std::string(name) + "[" + std::to_string(i) + "]", k, items[i], true);
  }

 private:
  std::string comment(const std::string& path) const {
    for (const auto& [p, c] : o_.comments)
      if (p == path) return c;
    return {};
  }
  const SceneWriteOptions& o_;
  std::ostringstream out_;
};

std::string range_text(const Range& r) {
  if (r.lo == -kInf && r.hi == kInf) return {};
  if (r.hi == kInf) return (r.lo_open ? "> " : "≥ ") + num(r.lo);
  return (r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
}

template <class S>
std::string table(const std::vector<Key<S>>& keys, const S& defaults) {
  std::ostringstream t;
  t << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const Key<S>& k : keys) {
    std::string dflt;
    if (k.required) dflt = "**required**";
    else if (!k.dflt.empty()) dflt = std::string(k.dflt);
    else if (const std::string v = k.value ? k.value(defaults) : std::string(); !v.empty())
      dflt = "`" + (k.type == "string" && v.size() >= 2 ? v.substr(1, v.size() - 2) : v) + "`" +
             (k.note.empty() ? "" : " " + std::string(k.note));
    else dflt = "—";
    std::string allowed = k.names ? k.names() : range_text(k.range);
    if (!k.cond.empty()) allowed += (allowed.empty() ? "" : "; ") + std::string(k.cond);
    t << "| `" << k.name << "` | " << k.type << " | " << k.unit << " | " << dflt << " | " << allowed << " | "
      << k.meaning << " |\n";
  }
  return t.str();
}

// The generated table of a docs section id ("eos", "materials[i]", ...); empty if unknown.
std::string table_of(const std::string& id) {
  if (id == "top") return table(top_keys(), SceneConfig{});
  if (id == "time") return table(time_keys(), SceneConfig{});
  if (id == "kernel") return table(kernel_keys(), KernelConfig{});
  if (id == "eos") return table(eos_keys(), EosConfig{});
  if (id == "viscosity") return table(viscosity_keys(), ViscosityConfig{});
  if (id == "walls") return table(walls_keys(), WallsConfig{});
  if (id == "pore_water") return table(pore_water_keys(), PoreWaterConfig{});
  if (id == "density_diffusion") return table(density_diffusion_keys(), DensityDiffusionConfig{});
  if (id == "integrator") return table(integrator_keys(), IntegratorConfig{});
  if (id == "neighbours") return table(neighbours_keys(), NeighbourConfig{});
  if (id == "domain") return table(domain_keys(), DomainConfig{});
  if (id == "output") return table(output_keys(), OutputConfig{});
  if (id == "georef") return table(georef_keys(), Georef{});
  if (id == "fluid[i]") return table(fluid_keys(), FluidBox{});
  if (id == "boundaries[i]") return table(boundary_keys(), BoundaryBox{});
  if (id == "motions[i]") return table(motion_keys(), Motion{});
  if (id == "materials[i]") return table(material_keys(), Material{});
  if (id == "gauges[i]") return table(gauge_keys(), GaugeConfig{});
  if (id == "inlets[i]") return table(inlet_keys(), Inlet{});
  return {};
}

}  // namespace

std::string write_scene(const SceneConfig& s, const SceneWriteOptions& o) {
  Writer w(o);
  w.comment_lines(o.header);
  w.keys(0, "", top_keys(), s);
  w.section("time", time_keys(), s);
  w.section("kernel", kernel_keys(), s.kernel);
  w.section("eos", eos_keys(), s.eos);
  w.section("viscosity", viscosity_keys(), s.viscosity);
  w.section("walls", walls_keys(), s.walls);
  if (s.has_pore_pressure()) w.section("pore_water", pore_water_keys(), s.pore_water);
  w.section("density_diffusion", density_diffusion_keys(), s.density_diffusion);
  w.section("integrator", integrator_keys(), s.integrator);
  w.section("neighbours", neighbours_keys(), s.neighbours);
  w.section("domain", domain_keys(), s.domain);
  w.section("output", output_keys(), s.output);
  if (s.georef.present) w.section("georef", georef_keys(), s.georef);
  w.list("materials", material_keys(), s.materials);
  w.list("motions", motion_keys(), s.motions);
  w.list("fluid", fluid_keys(), s.fluid);
  w.list("boundaries", boundary_keys(), s.boundaries);
  w.list("gauges", gauge_keys(), s.gauges);
  w.list("inlets", inlet_keys(), s.inlets);
  return w.str();
}

std::string scene_key_table(const std::string& section) {
  const std::string t = table_of(section);
  if (t.empty()) throw InputError("no scene section '" + section + "' in the schema");
  return t;
}

std::string update_scene_docs(const std::string& md, const std::string& name) {
  static const std::string open = "<!-- keys: ", close = "<!-- /keys -->";
  std::string out;
  size_t at = 0;
  for (;;) {
    const size_t b = md.find(open, at);
    if (b == std::string::npos) break;
    const size_t e = md.find(" -->", b + open.size());
    const size_t c = md.find(close, b);
    if (e == std::string::npos || c == std::string::npos || c < e)
      throw InputError(name + ": an unclosed '" + open + "...' block (expected '" + close + "')");
    const std::string id = md.substr(b + open.size(), e - b - open.size());
    std::string t;
    try {
      t = scene_key_table(id);
    } catch (const InputError& err) {
      throw InputError(name + ": " + err.what());
    }
    out += md.substr(at, e + 4 - at) + "\n" + t;
    at = c;
  }
  return out + md.substr(at);
}

}  // namespace sekiryu
