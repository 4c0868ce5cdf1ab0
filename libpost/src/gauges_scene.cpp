// Gauges declared in a scene: the `gauges:` section, its checks, and the gauges of a run.
#include "sekiryu/post/gauges.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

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


GaugeSet gauge_set(const std::vector<GaugeConfig>& gauges) {
  GaugeSet set;
  for (const GaugeConfig& g : gauges) {
    switch (g.type) {
      case GaugeKind::point:
        set.points.push_back({g.name, g.position.x, g.position.y, g.position.z});
        break;
      case GaugeKind::wall:
        set.walls.push_back({g.name, g.min.value_or(Vec3d{}), g.max.value_or(Vec3d{}), g.normal});
        break;
      case GaugeKind::section: {
        SectionGauge s;
        s.name = g.name;
        s.point = g.point;
        s.normal = g.normal;
        s.min = g.min.value_or(s.min);
        s.max = g.max.value_or(s.max);
        set.sections.push_back(s);
        break;
      }
    }
  }
  return set;
}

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
  return gauge_set(parse_scene_gauges(yaml_text, file));
}

RunGauges run_gauges(const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& first) {
  RunGauges g;
  if (const std::optional<GaugeEos> eos = eos_from_meta(m)) {
    // Messages name the scene file the run read: the text is that file's, line for line.
    const std::string name = m.scene_file.empty() ? snapshot + " (run/scene_text)" : m.scene_file;
    const std::vector<GaugeConfig> gauges = parse_scene_gauges(m.run.scene_text, name);
    check_gauges_in_domain(gauges, m.run.domain_min, m.run.domain_max, m.dimension, name);
    g.set = gauge_set(gauges);
    g.eos = *eos;
    return g;
  }
  if (m.scene_file.empty() || !fs::exists(m.scene_file))
    throw InputError(snapshot + ": the snapshot carries no run constants and the run's scene file '" +
                     m.scene_file + "' is not there: its gauges (and c0) are unknown");
  const SceneConfig scene = load_scene(m.scene_file);
  if (scene.gauges.empty()) return g;
  derive(scene, first);  // checks the gauges against the domain the solver had
  g.set = gauge_set(scene.gauges);
  g.eos = eos_from_scene(scene, first);
  return g;
}

}  // namespace sekiryu::post
