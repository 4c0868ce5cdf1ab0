// Particles on one xy lattice of cell centres. Per column, from the bottom up: terrain
// boundary layers, erodible bed (replacing the top of the terrain under erosion zones, so the
// bed surface is the DTM surface), a dam or building standing on the surface, source fluid.
// Columns are decided first (counts only); nothing is allocated before the particle limit
// is checked.
#include "sekiryu/terrain/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "sekiryu/sim/scene.h"
#include "sph/eos.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

using detail::num;

std::string too_many(size_t n, const GenerateOptions& o, const std::string& what) {
  const double gib = double(n) * o.bytes_per_particle / (1024.0 * 1024.0 * 1024.0);
  char b[64];
  std::snprintf(b, sizeof b, "%.2f GiB", gib);
  return what + " needs " + std::to_string(n) + " particles at dp = " + num(o.dp) + " m (about " + b +
         " at " + num(o.bytes_per_particle) + " bytes/particle), more than the limit of " +
         std::to_string(o.max_particles) + "; raise dp or the limit (--max-particles)";
}

bool inside(const Bounds2& outer, const Bounds2& inner) {
  return inner.xmin >= outer.xmin && inner.xmax <= outer.xmax && inner.ymin >= outer.ymin && inner.ymax <= outer.ymax;
}

std::string bstr(const Bounds2& b) {
  return "[" + num(b.xmin) + ", " + num(b.ymin) + "] - [" + num(b.xmax) + ", " + num(b.ymax) + "]";
}

std::string at(double x, double y) { return "(" + num(x) + ", " + num(y) + ")"; }

double target_volume(const Source& s) { return s.volume ? *s.volume : s.shape.area * s.depth.value_or(0.0); }

std::string material_name(const GenerateOptions& o, int m) {
  return o.materials.empty() ? std::string() : o.materials[size_t(m)].name;
}

double material_rho0(const GenerateOptions& o, int m) {
  return o.materials.empty() ? o.rho0 : o.materials[size_t(m)].rho0;
}

void check_material(const GenerateOptions& o, int m, const std::string& who) {
  const int n = int(o.materials.size());
  if (m < 0 || m >= std::max(n, 1))
    throw InputError(who + ": material index " + std::to_string(m) + " is not one of the " + std::to_string(n) +
                     " materials");
}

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

// Lattice columns whose centres lie inside a polygon, as (global i, global j, x, y).
template <class F>
void columns_in(const Polygon& poly, double dp, F&& f) {
  const int64_t gj0 = int64_t(std::floor(poly.bounds.ymin / dp)), gj1 = int64_t(std::ceil(poly.bounds.ymax / dp));
  for (int64_t gj = gj0; gj <= gj1; ++gj) {
    const double y = (double(gj) + 0.5) * dp;
    for (const auto& [xa, xb] : poly.spans(y))
      for (int64_t gi = int64_t(std::ceil(xa / dp - 0.5)); (double(gi) + 0.5) * dp < xb; ++gi)
        f(gi, gj, (double(gi) + 0.5) * dp, y);
  }
}

}  // namespace

double tait_density(double rho0, double pressure, double c0, double gamma) {
  return sph::TaitT<double>::make(rho0, c0, gamma).density(pressure);
}

size_t estimate_particles(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
                          const GenerateOptions& o, const std::vector<ErosionZone>& zones) {
  const double a = area ? area->area : double(dtm.valid_count()) * dtm.cell_area();
  double n = a / (o.dp * o.dp) * o.layers;
  for (const Source& s : sources) n += target_volume(s) / (o.dp * o.dp * o.dp);
  for (const ErosionZone& z : zones) n += z.shape.area * z.depth.value_or(0.0) / (o.dp * o.dp * o.dp);
  return n > 1e18 ? size_t(1e18) : size_t(std::ceil(n));
}

Model generate(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& o,
               const std::vector<ErosionZone>& zones, const std::vector<Structure>& structures,
               const std::vector<Boulder>& boulders) {
  check_inputs(dtm, area, sources, o, zones, structures);
  if (const size_t est = estimate_particles(dtm, area, sources, o, zones); est > o.max_particles)
    throw InputError(too_many(est, o, dtm.file));
  const double dp = o.dp;
  const Bounds2 ext = area ? area->bounds : dtm.valid_bounds();
  const int64_t i0 = int64_t(std::floor(ext.xmin / dp)), i1 = int64_t(std::ceil(ext.xmax / dp));
  const int64_t j0 = int64_t(std::floor(ext.ymin / dp)), j1 = int64_t(std::ceil(ext.ymax / dp));
  const int64_t nxc = std::max<int64_t>(i1 - i0, 1), nyc = std::max<int64_t>(j1 - j0, 1);
  if (double(nxc) * double(nyc) > 4.0 * double(o.max_particles) + 1e6)
    throw InputError(too_many(size_t(nxc * nyc), o, dtm.file + " (lattice columns of the bounding box)"));
  auto cx = [&](int64_t i) { return (double(i0 + i) + 0.5) * dp; };
  auto cy = [&](int64_t j) { return (double(j0 + j) + 0.5) * dp; };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const size_t ncols = size_t(nxc * nyc);

  // Surface per lattice column (NaN: outside the area or nodata).
  std::vector<double> zs(ncols, nan);
  for (int64_t j = 0; j < nyc; ++j) {
    const double y = cy(j);
    std::vector<std::pair<double, double>> sp;
    if (area) sp = area->spans(y);
    size_t k = 0;
    for (int64_t i = 0; i < nxc; ++i) {
      const double x = cx(i);
      if (area) {
        while (k < sp.size() && sp[k].second <= x) ++k;
        if (k >= sp.size() || x < sp[k].first) continue;
      }
      if (auto z = dtm.elevation(x, y)) zs[size_t(j * nxc + i)] = *z;
    }
  }
  // A polygon's column (global lattice index) inside the modelled terrain, or an error.
  auto column = [&](int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) {
    const int64_t i = gi - i0, j = gj - j0;
    if (i < 0 || j < 0 || i >= nxc || j >= nyc || (area && !area->contains(x, y)))
      throw InputError(who + ": the " + what + " reaches outside the computation area" +
                       (area ? " " + area->label() : std::string()) + " at " + at(x, y));
    const size_t c = size_t(j * nxc + i);
    if (std::isnan(zs[c]))
      throw InputError(who + ": the DTM " + dtm.file + " has nodata under the " + what + " at " + at(x, y));
    return c;
  };

  Model m;
  m.dp = dp;

  // Structures: per column the particle count above the ground and whether only the roof is
  // drawn (inside a building, more than `layers` columns from its walls).
  std::vector<int32_t> st_n(ncols, 0);
  std::vector<int16_t> st_owner(ncols, 0);  // 1 + structure index
  std::vector<uint8_t> roof_only(ncols, 0);
  for (size_t si = 0; si < structures.size(); ++si) {
    const Structure& s = structures[si];
    StructureReport rep;
    rep.label = s.label();
    rep.height = s.height;
    std::vector<size_t> cols;
    const int16_t owner = int16_t(si + 1);
    if (s.type == Structure::Type::building) {
      rep.type = "building";
      columns_in(s.footprint, dp, [&](int64_t gi, int64_t gj, double x, double y) {
        const size_t c = column(gi, gj, x, y, rep.label, "building");
        if (st_owner[c]) return;
        st_owner[c] = owner;
        cols.push_back(c);
      });
      const int32_t n = std::max<int32_t>(1, int32_t(std::lround(s.height / dp)));
      for (size_t c : cols) {
        const int64_t i = int64_t(c) % nxc, j = int64_t(c) / nxc;
        bool wall = false;  // a column within `layers` of the outside (or of the lattice edge)
        for (int64_t b = j - o.layers; b <= j + o.layers && !wall; ++b)
          for (int64_t a = i - o.layers; a <= i + o.layers && !wall; ++a)
            wall = a < 0 || b < 0 || a >= nxc || b >= nyc || st_owner[size_t(b * nxc + a)] != owner;
        st_n[c] = n;
        roof_only[c] = !wall && n > o.layers;
        rep.particles += size_t(roof_only[c] ? o.layers : n);
        rep.top_z = std::max(rep.top_z, zs[c] + n * dp);
      }
    } else {
      rep.type = "check_dam";
      // A band at least dp / sqrt(2) either side of the axis is 4-connected on the lattice,
      // so flow cannot pass between its columns whatever the axis' direction.
      const double half = std::max(0.5 * s.thickness, dp * (0.5 * std::sqrt(2.0) + 1e-6));
      rep.effective_thickness = 2 * half;
      const Bounds2& b = s.axis.bounds;
      std::vector<size_t> band;
      for (int64_t gj = int64_t(std::floor((b.ymin - half) / dp)); gj <= int64_t(std::ceil((b.ymax + half) / dp)); ++gj)
        for (int64_t gi = int64_t(std::floor((b.xmin - half) / dp)); gi <= int64_t(std::ceil((b.xmax + half) / dp)); ++gi) {
          const double x = (double(gi) + 0.5) * dp, y = (double(gj) + 0.5) * dp;
          if (s.axis.distance(x, y) > half) continue;
          const size_t c = column(gi, gj, x, y, rep.label, "check dam");
          if (!st_owner[c]) band.push_back(c);
        }
      if (band.empty()) throw InputError(rep.label + ": covers no lattice column at dp = " + num(dp) + " m");
      // Height is measured on the axis (the thalweg where it crosses the channel), so on a
      // slope the dam's upstream face is lower and its downstream face taller, crest level.
      double ground = 1e300;
      for (const Ring& part : s.axis.parts)
        for (size_t k = 0; k + 1 < part.size(); ++k) {
          const double len = std::hypot(part[k + 1][0] - part[k][0], part[k + 1][1] - part[k][1]);
          const int n = std::max(1, int(std::ceil(len / (0.25 * dp))));
          for (int q = 0; q <= n; ++q) {
            const double t = double(q) / n;
            if (const auto z = dtm.elevation(part[k][0] + t * (part[k + 1][0] - part[k][0]),
                                             part[k][1] + t * (part[k + 1][1] - part[k][1])))
              ground = std::min(ground, *z);
          }
        }
      if (!(ground < 1e300)) throw InputError(rep.label + ": the DTM " + dtm.file + " has no ground along the dam's axis");
      rep.crest_z = s.crest_z ? *s.crest_z : ground + s.height;
      for (size_t c : band) {
        const int32_t n = int32_t(std::floor((rep.crest_z - zs[c]) / dp + 1e-9));
        if (n <= 0) continue;  // the bank stands above the crest here
        st_owner[c] = owner;
        st_n[c] = n;
        cols.push_back(c);
        rep.particles += size_t(n);
        rep.top_z = std::max(rep.top_z, zs[c] + n * dp);
      }
      if (cols.empty())
        throw InputError(rep.label + ": the crest at z = " + num(rep.crest_z) + " m lies below the ground under the whole dam");
    }
    rep.columns = cols.size();
    m.structure += rep.particles;
    m.structures.push_back(rep);
  }

  // Boulders: lattice points z = surface + k dp (k >= 1) inside the placed mesh, so they keep
  // the lattice's spacing to the terrain, to each other and to the flow.
  struct BPoint { size_t c; int32_t k; };
  std::vector<std::vector<BPoint>> bpoints(boulders.size());
  std::vector<uint8_t> boulder_col(boulders.empty() ? 0 : ncols, 0);
  {
    std::unordered_map<uint64_t, size_t> owner;  // (column, k) -> boulder
    for (size_t bi = 0; bi < boulders.size(); ++bi) {
      const Boulder& b = boulders[bi];
      TriMesh mesh = b.mesh;
      const V3 lo0 = mesh.lo(), hi0 = mesh.hi();
      double shift = 0;
      if (b.z) {
        shift = *b.z;
      } else {  // rest on the ground: the lowest vertex above the terrain under it by dp/2
        shift = -1e300;
        for (const V3& v : mesh.v) {
          const auto g = dtm.elevation(v[0], v[1]);
          if (!g) throw InputError(b.label + ": the DTM " + dtm.file + " has no ground under the boulder at " + at(v[0], v[1]));
          shift = std::max(shift, *g + 0.5 * dp - v[2]);
        }
      }
      for (V3& v : mesh.v) v[2] += shift;
      BoulderReport rep;
      rep.label = b.label;
      rep.mesh = b.mesh.file;
      rep.diameter = b.diameter;
      rep.mesh_volume = mesh.volume();
      rep.mass = b.density * rep.mesh_volume;
      const V3 g = mesh.centroid();
      rep.centre = {g[0], g[1], g[2]};
      const auto in = mesh.inertia();
      for (size_t k = 0; k < 9; ++k) rep.inertia[k] = b.density * in[k];
      const double zlo = lo0[2] + shift, zhi = hi0[2] + shift;
      for (int64_t gj = int64_t(std::floor(lo0[1] / dp)); gj <= int64_t(std::ceil(hi0[1] / dp)); ++gj)
        for (int64_t gi = int64_t(std::floor(lo0[0] / dp)); gi <= int64_t(std::ceil(hi0[0] / dp)); ++gi) {
          const double x = (double(gi) + 0.5) * dp, y = (double(gj) + 0.5) * dp;
          if (x < lo0[0] || x > hi0[0] || y < lo0[1] || y > hi0[1]) continue;
          std::optional<size_t> c;
          const int64_t i = gi - i0, j = gj - j0;
          const bool in_grid = i >= 0 && j >= 0 && i < nxc && j < nyc;
          const double zsurf = in_grid ? zs[size_t(j * nxc + i)] : nan;
          if (std::isnan(zsurf)) {  // outside the modelled terrain: an error if the boulder reaches here
            for (double z = zlo; z <= zhi; z += dp)
              if (mesh.contains({x, y, z})) column(gi, gj, x, y, rep.label, "boulder");
            continue;
          }
          const int32_t k0 = std::max<int32_t>(1, int32_t(std::ceil((zlo - zsurf) / dp)));
          const int32_t k1 = int32_t(std::floor((zhi - zsurf) / dp));
          for (int32_t k = k0; k <= k1; ++k) {
            if (!mesh.contains({x, y, zsurf + k * dp})) continue;
            if (!c) c = column(gi, gj, x, y, rep.label, "boulder");
            if (st_owner[*c])
              throw InputError(rep.label + ": the boulder overlaps " + m.structures[size_t(st_owner[*c] - 1)].label + " at " + at(x, y));
            const uint64_t key = (uint64_t(*c) << 20) ^ uint64_t(k);
            if (const auto [it, fresh] = owner.emplace(key, bi); !fresh)
              throw InputError(rep.label + ": the boulder overlaps " + boulders[it->second].label + " at " + at(x, y) + ", z = " +
                               num(zsurf + k * dp));
            bpoints[bi].push_back({*c, k});
            boulder_col[*c] = 1;
          }
        }
      if (bpoints[bi].empty())
        throw InputError(rep.label + ": the boulder (" + num(rep.mesh_volume) + " m3) holds no lattice point at dp = " + num(dp) + " m");
      rep.particles = bpoints[bi].size();
      rep.particle_volume = double(rep.particles) * dp * dp * dp;
      m.boulder += rep.particles;
      m.boulders.push_back(rep);
    }
  }

  // Erosion zones: bed particles per column, z = surface - k dp (k = 0 .. n-1), the volume
  // matched per zone as for sources, the count spread in proportion to each column's depth.
  std::vector<int32_t> nbed(ncols, 0);
  std::vector<uint8_t> bed_mat(ncols, 0);
  std::vector<uint8_t> bed_claimed(zones.empty() ? 0 : ncols, 0);
  for (const ErosionZone& z : zones) {
    BedReport rep;
    rep.label = z.shape.label();
    rep.material = material_name(o, z.material);
    rep.polygon_area = z.shape.area;
    std::vector<std::pair<size_t, double>> cols;  // column, target depth
    double dsum = 0;
    columns_in(z.shape, dp, [&](int64_t gi, int64_t gj, double x, double y) {
      const size_t c = column(gi, gj, x, y, rep.label, "erosion zone");
      if (st_n[c] > 0) {  // dams and buildings stand on the terrain: no bed under them
        ++rep.structure_columns;
        return;
      }
      if (bed_claimed[c]) return;  // overlapping zones: the first keeps the column
      bed_claimed[c] = 1;
      double d = 0;
      if (z.depth) {
        d = *z.depth;
      } else {
        const auto v = z.depth_raster->elevation(x, y);
        if (!v)
          throw InputError(rep.label + ": the bed-depth raster " + z.depth_raster->file + " has no value (nodata or outside) at " +
                           at(x, y));
        if (!(*v >= 0))
          throw InputError(rep.label + ": the bed-depth raster " + z.depth_raster->file + " gives bed_depth = " + num(*v) +
                           " m at " + at(x, y) + ": must be >= 0");
        d = *v;
      }
      cols.emplace_back(c, d);
      dsum += d;
    });
    const size_t all = cols.size() + rep.structure_columns;
    if (all == 0) throw InputError(rep.label + ": covers no lattice column at dp = " + num(dp) + " m (area " + num(z.shape.area) + " m2)");
    rep.mean_depth = cols.empty() ? 0 : dsum / double(cols.size());
    // The polygon's area, not the lattice's footprint of it, less what structures cover.
    rep.target_volume = z.shape.area * (cols.empty() ? 0.0 : dsum / double(all));
    const double target_n = rep.target_volume / (dp * dp * dp);
    if (target_n > double(o.max_particles)) throw InputError(too_many(size_t(target_n), o, rep.label));
    const size_t n = size_t(std::llround(target_n));
    double cum = 0;
    size_t given = 0;
    for (const auto& [c, d] : cols) {
      cum += d;
      const size_t upto = dsum > 0 ? size_t(std::llround(double(n) * cum / dsum)) : 0;
      const int32_t k = int32_t(upto - given);
      given = upto;
      nbed[c] = k;
      bed_mat[c] = uint8_t(z.material);
      if (k > 0) ++rep.columns;
      rep.max_depth = std::max(rep.max_depth, k * dp);
    }
    rep.particles = n;
    rep.volume = double(n) * dp * dp * dp;
    m.bed += n;
    m.beds.push_back(rep);
  }

  // Source columns: (column, particle count, material), volume matched per polygon by
  // spreading the particle count evenly (Bresenham) over the polygon's columns.
  struct Col { size_t c; int32_t n; int material; };
  std::vector<Col> fluid_cols;
  std::vector<uint8_t> claimed(ncols, 0);
  size_t nf = 0;
  for (const Source& s : sources) {
    SourceReport rep;
    rep.label = s.shape.label();
    rep.material = material_name(o, s.material);
    rep.polygon_area = s.shape.area;
    rep.target_volume = target_volume(s);
    std::vector<size_t> cols;
    columns_in(s.shape, dp, [&](int64_t gi, int64_t gj, double x, double y) {
      const size_t c = column(gi, gj, x, y, rep.label, "source");
      if (st_owner[c])
        throw InputError(rep.label + ": the source overlaps " + m.structures[size_t(st_owner[c] - 1)].label + " at " +
                         at(x, y) + "; a source must lie beside dams and buildings");
      if (!boulder_col.empty() && boulder_col[c])
        throw InputError(rep.label + ": the source overlaps a boulder at " + at(x, y) + "; place boulders beside sources");
      if (claimed[c]) return;  // overlapping sources: the first one keeps the column
      claimed[c] = 1;
      cols.push_back(c);
    });
    if (cols.empty())
      throw InputError(rep.label + ": covers no lattice column at dp = " + num(dp) + " m (area " + num(s.shape.area) + " m2)");
    const double target_n = rep.target_volume / (dp * dp * dp);
    if (target_n > double(o.max_particles)) throw InputError(too_many(size_t(target_n), o, rep.label));
    const size_t n = size_t(std::llround(target_n));
    if (n == 0)
      throw InputError(rep.label + ": a volume of " + num(rep.target_volume) + " m3 is less than one particle (dp^3 = " +
                       num(dp * dp * dp) + " m3)");
    const size_t nc = cols.size();
    for (size_t q = 0; q < nc; ++q) {
      const int32_t k = int32_t((q + 1) * n / nc - q * n / nc);
      if (k > 0) fluid_cols.push_back({cols[q], k, s.material});
      rep.max_depth = std::max(rep.max_depth, k * dp);
    }
    rep.columns = nc;
    rep.particles = n;
    rep.volume = double(n) * dp * dp * dp;
    rep.mean_depth = double(n) * dp / double(nc);
    nf += n;
    m.sources.push_back(rep);
  }

  // Terrain boundary per column: `layers` below the top of the terrain (the surface, or the
  // bottom of the bed), plus enough to close the wall towards a lower neighbour on steep
  // ground or beside a bed (a drop of more than dp between columns).
  auto top_b = [&](size_t c) { return zs[c] - nbed[c] * dp; };
  std::vector<int32_t> ncol(ncols, 0);
  size_t nb = 0;
  for (int64_t j = 0; j < nyc; ++j)
    for (int64_t i = 0; i < nxc; ++i) {
      const size_t c = size_t(j * nxc + i);
      if (std::isnan(zs[c])) continue;
      const double z = top_b(c);
      double drop = 0;
      const int64_t di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int q = 0; q < 4; ++q) {
        const int64_t a = i + di[q], b = j + dj[q];
        if (a < 0 || b < 0 || a >= nxc || b >= nyc) continue;
        const size_t cn = size_t(b * nxc + a);
        if (!std::isnan(zs[cn])) drop = std::max(drop, z - top_b(cn));
      }
      const int32_t n = o.layers + int32_t(std::floor(drop / dp + 1e-9));
      ncol[c] = n;
      nb += size_t(n);
    }
  if (nb == 0) throw InputError(dtm.file + ": no lattice column at dp = " + num(dp) + " m holds valid terrain inside the computation area");

  const size_t total = nb + m.structure + m.boulder + m.bed + nf;
  if (total > o.max_particles) throw InputError(too_many(total, o, dtm.file));
  if (total > size_t(UINT32_MAX)) throw InputError(too_many(total, o, dtm.file + " (ids are 32-bit)"));

  // c0 from the deepest column of mass (source above bed), which sets the largest pressure.
  std::vector<float> over(zones.empty() ? 0 : ncols, 0.0f);  // Pa of source weight on the bed
  int32_t nmax = 0;
  for (const Col& col : fluid_cols) {
    nmax = std::max(nmax, col.n + nbed[col.c]);
    if (!over.empty()) over[col.c] = float(material_rho0(o, col.material) * o.g * col.n * dp);
  }
  for (int32_t k : nbed) nmax = std::max(nmax, k);
  m.max_depth = nmax * dp;
  m.c0 = o.zeta * std::sqrt(o.g * m.max_depth);

  // Fill.
  ParticleSet& p = m.particles;
  p.resize(total);
  m.layer.assign(total, -1);
  size_t n_at = 0;
  m.terrain_zmin = 1e300; m.terrain_zmax = -1e300;
  m.xmin = m.ymin = 1e300; m.xmax = m.ymax = -1e300;
  auto put = [&](double x, double y, double z, Kind kind, float rho, int16_t layer, int material) {
    p.pos[n_at] = {x, y, z};
    p.vel[n_at] = {0, 0, 0};
    p.rho[n_at] = rho;
    p.id[n_at] = uint32_t(n_at);
    p.kind[n_at] = uint8_t(kind);
    p.group[n_at] = 0;
    p.material[n_at] = uint8_t(material);
    m.layer[n_at] = layer;
    m.xmin = std::min(m.xmin, x); m.xmax = std::max(m.xmax, x);
    m.ymin = std::min(m.ymin, y); m.ymax = std::max(m.ymax, y);
    if (kind == Kind::boundary_fixed) {
      m.terrain_zmin = std::min(m.terrain_zmin, z);
      m.terrain_zmax = std::max(m.terrain_zmax, z);
    }
    ++n_at;
  };
  for (int64_t j = 0; j < nyc; ++j)
    for (int64_t i = 0; i < nxc; ++i) {
      const size_t c = size_t(j * nxc + i);
      for (int32_t l = 0; l < ncol[c]; ++l)
        put(cx(i), cy(j), top_b(c) - l * dp, Kind::boundary_fixed, float(o.rho0), int16_t(std::min<int32_t>(l, INT16_MAX)), 0);
    }
  for (size_t c = 0; c < ncols; ++c) {
    if (st_n[c] == 0) continue;
    const int64_t i = int64_t(c) % nxc, j = int64_t(c) / nxc;
    const int32_t k0 = roof_only[c] ? st_n[c] - o.layers + 1 : 1;
    for (int32_t k = k0; k <= st_n[c]; ++k) put(cx(i), cy(j), zs[c] + k * dp, Kind::boundary_fixed, float(o.rho0), -1, 0);
  }
  for (size_t bi = 0; bi < boulders.size(); ++bi) {
    m.boulders[bi].first = n_at;
    for (const BPoint& q : bpoints[bi]) {
      const int64_t i = int64_t(q.c) % nxc, j = int64_t(q.c) / nxc;
      put(cx(i), cy(j), zs[q.c] + q.k * dp, Kind::boundary_fixed, float(o.rho0), -1, 0);
    }
  }
  // Bed densities carry the weight of the source above them; the bed's free surface lies
  // half a spacing above its top particle, as for the fluid.
  for (size_t c = 0; c < ncols; ++c) {
    if (nbed[c] == 0) continue;
    const int64_t i = int64_t(c) % nxc, j = int64_t(c) / nxc;
    const int mat = bed_mat[c];
    const double rho0 = material_rho0(o, mat);
    for (int32_t k = 0; k < nbed[c]; ++k) {
      const double pressure = double(over[c]) + rho0 * o.g * (k + 0.5) * dp;
      put(cx(i), cy(j), zs[c] - k * dp, Kind::bed, float(tait_density(rho0, pressure, m.c0, o.gamma)), -1, mat);
    }
  }
  m.fluid_zmax = -1e300;
  for (const Col& col : fluid_cols) {
    const int64_t i = int64_t(col.c) % nxc, j = int64_t(col.c) / nxc;
    const double rho0 = material_rho0(o, col.material);
    const double surface = zs[col.c] + col.n * dp + 0.5 * dp;  // free surface half a spacing above the top
    for (int32_t k = 1; k <= col.n; ++k) {
      const double z = zs[col.c] + k * dp;
      put(cx(i), cy(j), z, Kind::fluid, float(tait_density(rho0, rho0 * o.g * (surface - z), m.c0, o.gamma)), -1,
          col.material);
      m.fluid_zmax = std::max(m.fluid_zmax, z);
    }
  }
  m.boundary = nb + m.structure + m.boulder;
  m.fluid = nf;
  return m;
}

}  // namespace sekiryu::terrain
