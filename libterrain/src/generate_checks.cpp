// Input checks of generate() and the helpers its messages share.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "generate_stages.h"
#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain::detail {

std::string too_many(size_t n, const GenerateOptions& o, const std::string& what) {
  const double gib = double(n) * o.bytes_per_particle / (1024.0 * 1024.0 * 1024.0);
  char b[64];
  std::snprintf(b, sizeof b, "%.2f GiB", gib);
  return what + " needs " + std::to_string(n) + " particles at dp = " + num(o.dp) + " m (about " + b +
         " at " + num(o.bytes_per_particle) + " bytes/particle), more than the limit of " +
         std::to_string(o.max_particles) + "; raise dp or the limit (--max-particles)";
}

namespace {

bool inside(const Bounds2& outer, const Bounds2& inner) {
  return inner.xmin >= outer.xmin && inner.xmax <= outer.xmax && inner.ymin >= outer.ymin && inner.ymax <= outer.ymax;
}

std::string bstr(const Bounds2& b) {
  return "[" + num(b.xmin) + ", " + num(b.ymin) + "] - [" + num(b.xmax) + ", " + num(b.ymax) + "]";
}

}  // namespace

std::string at(double x, double y) { return cat("(", num(x), ", ", num(y), ")"); }

double target_volume(const Source& s) { return s.volume ? *s.volume : s.shape.area * s.depth.value_or(0.0); }

std::string material_name(const GenerateOptions& o, int m) {
  return o.materials.empty() ? std::string() : o.materials[size_t(m)].name;
}

double material_rho0(const GenerateOptions& o, int m) {
  return o.materials.empty() ? o.rho0 : o.materials[size_t(m)].rho0;
}

namespace {

void check_material(const GenerateOptions& o, int m, const std::string& who) {
  const int n = int(o.materials.size());
  if (m < 0 || m >= std::max(n, 1))
    throw InputError(who + ": material index " + std::to_string(m) + " is not one of the " + std::to_string(n) +
                     " materials");
}

}  // namespace

void check_inputs(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& o,
                  const std::vector<ErosionZone>& zones, const std::vector<Structure>& structures) {
  if (!(o.dp > 0) || !std::isfinite(o.dp)) throw InputError("dp = " + num(o.dp) + " m: must be > 0");
  if (o.layers < 1 || o.layers > 50) throw InputError("layers = " + std::to_string(o.layers) + ": allowed [1, 50]");
  if (sources.empty()) throw InputError("no source polygon given (--source)");
  if (o.materials.size() > 255) throw InputError("more than 255 materials");
  const Bounds2 fp = dtm.footprint();
  if (area && !inside(fp, area->bounds))
    throw InputError(area->label() + ": the computation area " + bstr(area->bounds) + " reaches outside the DTM " +
                     dtm.file + " " + bstr(fp));
  for (const Source& s : sources) {
    if (!inside(fp, s.shape.bounds))
      throw InputError(s.shape.label() + ": the source " + bstr(s.shape.bounds) + " lies (partly) outside the DTM " +
                       dtm.file + " " + bstr(fp));
    if (s.volume && !(*s.volume > 0))
      throw InputError(s.shape.label() + ": volume = " + num(*s.volume) + " m3: must be > 0");
    if (!s.volume) {
      if (!s.depth)
        throw InputError(s.shape.label() + ": no depth: give the attribute `depth` (m) or `volume` (m3), or --depth");
      if (!(*s.depth > 0)) throw InputError(s.shape.label() + ": depth = " + num(*s.depth) + " m: must be > 0");
    }
    check_material(o, s.material, s.shape.label());
    if (!o.materials.empty() && o.materials[size_t(s.material)].erodible)
      throw InputError(s.shape.label() + ": material '" + material_name(o, s.material) +
                       "' is erodible (a bed material); a source needs a non-erodible material (define one with the "
                       "same properties and erodible: false)");
  }
  for (const ErosionZone& z : zones) {
    if (!inside(fp, z.shape.bounds))
      throw InputError(z.shape.label() + ": the erosion zone " + bstr(z.shape.bounds) +
                       " lies (partly) outside the DTM " + dtm.file + " " + bstr(fp));
    if (z.depth && !(*z.depth > 0))
      throw InputError(z.shape.label() + ": bed_depth = " + num(*z.depth) + " m: must be > 0");
    if (!z.depth && !z.depth_raster)
      throw InputError(z.shape.label() + ": no bed depth: give the attribute `bed_depth` (m), --bed-depth or "
                       "--bed-depth-raster");
    if (o.materials.empty())
      throw InputError(z.shape.label() + ": an erosion zone needs materials (--materials) with an erodible one");
    check_material(o, z.material, z.shape.label());
    if (!o.materials[size_t(z.material)].erodible)
      throw InputError(z.shape.label() + ": material '" + material_name(o, z.material) +
                       "' is not erodible; a bed needs a material with erodible: true");
  }
  for (const Structure& s : structures) {
    const bool dam = s.type == Structure::Type::check_dam;
    Bounds2 b = dam ? s.axis.bounds : s.footprint.bounds;
    if (dam) {
      const double h = 0.5 * s.thickness;
      b = {b.xmin - h, b.ymin - h, b.xmax + h, b.ymax + h};
    }
    if (!inside(fp, b))
      throw InputError(s.label() + ": the " + (dam ? "check dam " : "building ") + bstr(b) +
                       " lies (partly) outside the DTM " + dtm.file + " " + bstr(fp));
    if (!s.crest_z && !(s.height > 0))
      throw InputError(s.label() + ": height = " + num(s.height) + " m: must be > 0");
    if (s.crest_z && !std::isfinite(*s.crest_z)) throw InputError(s.label() + ": crest_z is not a number");
    if (dam && !(s.thickness > 0))
      throw InputError(s.label() + ": thickness = " + num(s.thickness) + " m: must be > 0");
  }
}

}  // namespace sekiryu::terrain::detail
