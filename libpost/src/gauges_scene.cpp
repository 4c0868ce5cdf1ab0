// Gauges declared in a scene: the `gauges:` section, its checks, and the gauges of a run.
#include "sekiryu/post/gauges.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "format.h"
#include "gauges_internal.h"
#include "sekiryu/sim/engine.h"  // derive
#include "sekiryu/sim/scene.h"   // InputError, load_scene

namespace sekiryu::post {
namespace fs = std::filesystem;

namespace detail {

void check_names(const GaugeSet& gauges) {
  std::set<std::string> names;
  auto check_name = [&](const std::string& n) {
    if (n.empty()) throw InputError("gauges: a gauge has an empty name");
    if (n.find_first_of("/\\") != std::string::npos)
      throw InputError("gauges: gauge name '" + n + "' holds a path separator");
    if (!names.insert(n).second) throw InputError("gauges: two gauges are named '" + n + "'");
  };
  for (const auto& g : gauges.points) check_name(g.name);
  for (const auto& g : gauges.walls) {
    check_name(g.name);
    if (!(norm2(g.normal) > 0)) throw InputError("gauges: wall gauge '" + g.name + "' has a zero normal");
    if (g.min.x > g.max.x || g.min.y > g.max.y || g.min.z > g.max.z)
      throw InputError("gauges: wall gauge '" + g.name + "' has min > max");
  }
  for (const auto& g : gauges.sections) {
    check_name(g.name);
    if (!(norm2(g.normal) > 0)) throw InputError("gauges: section '" + g.name + "' has a zero normal");
    if (g.min.x > g.max.x || g.min.y > g.max.y || g.min.z > g.max.z)
      throw InputError("gauges: section '" + g.name + "' has min > max");
  }
}

}  // namespace detail

namespace {

using detail::check_names;

using detail::num;

std::string where(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

Vec3d vec3(const YAML::Node& n, const std::string& file, const std::string& key, int dim) {
  if (!n.IsSequence() || (n.size() != 3 && !(dim == 2 && n.size() == 2)))
    throw InputError(where(file, n) + ": " + key + ": expected [x, y, z]" + (dim == 2 ? " or [x, z]" : "") +
                     ", got '" + YAML::Dump(n) + "'");
  double v[3];
  for (size_t i = 0; i < n.size(); ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where(file, n) + ": " + key + "[" + std::to_string(i) + "]: '" + n[i].Scalar() +
                       "' is not a number");
    }
    if (!std::isfinite(v[i])) throw InputError(where(file, n) + ": " + key + ": not finite");
  }
  if (n.size() == 2) return {v[0], 0.0, v[1]};
  return {v[0], v[1], v[2]};
}

}  // namespace

GaugeSet load_gauges(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file + ": scene file not found");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(file + ": cannot read the scene file");
  return parse_gauges(text.str(), file);
}

GaugeSet parse_gauges(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": " + e.what());
  }
  GaugeSet set;
  const YAML::Node list = root["gauges"];
  if (!list) return set;
  const int dim = root["dimension"] ? root["dimension"].as<int>(3) : 3;
  if (!list.IsSequence()) throw InputError(where(file, list) + ": gauges: expected a list of gauges");
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node g = list[i];
    const std::string at = "gauges[" + std::to_string(i) + "]";
    if (!g.IsMap()) throw InputError(where(file, g) + ": " + at + ": expected a mapping with name and type");
    const std::string type = g["type"] ? g["type"].Scalar() : "";
    const std::string name = g["name"] ? g["name"].Scalar() : "";
    if (name.empty()) throw InputError(where(file, g) + ": " + at + ".name: required");
    const std::string key = at + " '" + name + "'";
    std::set<std::string> allowed = {"name", "type"};
    auto need = [&](const char* k) {
      allowed.insert(k);
      if (!g[k]) throw InputError(where(file, g) + ": " + key + ": '" + k + "' is required for a " + type + " gauge");
      return vec3(g[k], file, key + "." + k, dim);
    };
    auto maybe = [&](const char* k, Vec3d dflt) {
      allowed.insert(k);
      return g[k] ? vec3(g[k], file, key + "." + k, dim) : dflt;
    };
    if (type == "point") {
      const Vec3d x = need("position");
      set.points.push_back({name, x.x, x.y, x.z});
    } else if (type == "wall") {
      set.walls.push_back({name, need("min"), need("max"), need("normal")});
    } else if (type == "section") {
      SectionGauge s;
      s.name = name;
      s.point = need("point");
      s.normal = need("normal");
      s.min = maybe("min", s.min);
      s.max = maybe("max", s.max);
      set.sections.push_back(s);
    } else {
      throw InputError(where(file, g) + ": " + key + ".type: '" + type + "'; valid: point, wall, section");
    }
    for (const auto& kv : g) {
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string valid;
        for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        throw InputError(where(file, kv.first) + ": " + key + ": unknown key '" + k + "' for a " + type +
                         " gauge; valid: " + valid);
      }
    }
  }
  try {
    check_names(set);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  return set;
}

void check_in_domain(const GaugeSet& set, const Vec3d& lo, const Vec3d& hi, int dim, const std::string& file) {
  auto in = [&](const Vec3d& x) {
    return x.x >= lo.x && x.x <= hi.x && x.z >= lo.z && x.z <= hi.z && (dim == 2 || (x.y >= lo.y && x.y <= hi.y));
  };
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
  auto str = [](const Vec3d& x) {
    std::string s(1, '[');
    s += num(x.x);
    s += ", ";
    s += num(x.y);
    s += ", ";
    s += num(x.z);
    s += ']';
    return s;
  };
  const std::string dom = "the domain " + str(lo) + " .. " + str(hi);
  for (const auto& g : set.points)
    if (!in({g.x, g.y, g.z}))
      throw InputError(file + ": gauge '" + g.name + "': position " + str({g.x, g.y, g.z}) + " lies outside " + dom);
  for (const auto& g : set.walls) {
    const bool overlap = g.max.x >= lo.x && g.min.x <= hi.x && g.max.z >= lo.z && g.min.z <= hi.z &&
                         (dim == 2 || (g.max.y >= lo.y && g.min.y <= hi.y));
    if (!overlap)
      throw InputError(file + ": gauge '" + g.name + "': box " + str(g.min) + " .. " + str(g.max) + " lies outside " + dom);
  }
  for (const auto& g : set.sections)
    if (!in(g.point))
      throw InputError(file + ": gauge '" + g.name + "': point " + str(g.point) + " lies outside " + dom);
}

RunGauges run_gauges(const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& first) {
  RunGauges g;
  if (const std::optional<GaugeEos> eos = eos_from_meta(m)) {
    // Messages name the scene file the run read: the text is that file's, line for line.
    const std::string name = m.scene_file.empty() ? snapshot + " (run/scene_text)" : m.scene_file;
    g.set = parse_gauges(m.run.scene_text, name);
    if (!g.set.empty()) check_in_domain(g.set, m.run.domain_min, m.run.domain_max, m.dimension, name);
    g.eos = *eos;
    return g;
  }
  if (m.scene_file.empty() || !fs::exists(m.scene_file))
    throw InputError(snapshot + ": the snapshot carries no run constants and the run's scene file '" +
                     m.scene_file + "' is not there: its gauges (and c0) are unknown");
  g.set = load_gauges(m.scene_file);
  if (g.set.empty()) return g;
  const SceneConfig scene = load_scene(m.scene_file);
  const Derived d = derive(scene, first);
  check_in_domain(g.set, d.domain_min, d.domain_max, scene.dimension, m.scene_file);
  g.eos = eos_from_scene(scene, first);
  return g;
}

}  // namespace sekiryu::post
