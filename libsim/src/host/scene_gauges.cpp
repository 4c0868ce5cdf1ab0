// A scene's gauges against the run's domain: checked when the solver derives the domain (so a
// gauge outside it stops `sekiryu run` before the first step) and again by the products, which
// read the domain from the snapshots.
#include <string>
#include <vector>

#include "sekiryu/sim/scene.h"
#include "yaml_fields.h"  // num

namespace sekiryu {

void check_gauges_in_domain(const std::vector<GaugeConfig>& gauges, const Vec3d& lo, const Vec3d& hi, int dim,
                            const std::string& file) {
  auto in = [&](const Vec3d& x) {
    return x.x >= lo.x && x.x <= hi.x && x.z >= lo.z && x.z <= hi.z && (dim == 2 || (x.y >= lo.y && x.y <= hi.y));
  };
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
  auto str = [](const Vec3d& x) {
    std::string s(1, '[');
    s += scene_io::num(x.x);
    s += ", ";
    s += scene_io::num(x.y);
    s += ", ";
    s += scene_io::num(x.z);
    s += ']';
    return s;
  };
  const std::string dom = "the domain " + str(lo) + " .. " + str(hi);
  for (size_t k = 0; k < gauges.size(); ++k) {
    const GaugeConfig& g = gauges[k];
    const std::string at = (g.line.empty() ? file : g.line) + ": gauges[" + std::to_string(k) + "] '" + g.name + "': ";
    switch (g.type) {
      case GaugeKind::point:
        if (!in(g.position)) throw InputError(at + "position " + str(g.position) + " lies outside " + dom);
        break;
      case GaugeKind::section:
        if (!in(g.point)) throw InputError(at + "point " + str(g.point) + " lies outside " + dom);
        break;
      case GaugeKind::wall: {
        const Vec3d a = g.min.value_or(Vec3d{}), b = g.max.value_or(Vec3d{});
        const bool overlap = b.x >= lo.x && a.x <= hi.x && b.z >= lo.z && a.z <= hi.z &&
                             (dim == 2 || (b.y >= lo.y && a.y <= hi.y));
        if (!overlap) throw InputError(at + "box " + str(a) + " .. " + str(b) + " lies outside " + dom);
        break;
      }
    }
  }
}

}  // namespace sekiryu
