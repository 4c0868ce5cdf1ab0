// Erosion beds and sources on the lattice: volume-matched particle counts per column (generate()).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "generate_stages.h"
#include "rheology/yield.h"
#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain::detail {

namespace {

// The slope of the terrain surface at column c (central differences over the lattice columns,
// one-sided at an edge or beside nodata), as tan(theta).
double tan_slope(const Lattice& lat, size_t c) {
  const int64_t i = int64_t(c) % lat.nxc, j = int64_t(c) / lat.nxc;
  auto z = [&](int64_t a, int64_t b) {
    if (a < 0 || b < 0 || a >= lat.nxc || b >= lat.nyc) return std::numeric_limits<double>::quiet_NaN();
    return lat.zs[size_t(b * lat.nxc + a)];
  };
  auto derivative = [&](int64_t di, int64_t dj) {
    const double zp = z(i + di, j + dj), zm = z(i - di, j - dj), z0 = z(i, j);
    if (!std::isnan(zp) && !std::isnan(zm)) return (zp - zm) / (2 * lat.dp);
    if (!std::isnan(zp)) return (zp - z0) / lat.dp;
    if (!std::isnan(zm)) return (z0 - zm) / lat.dp;
    return 0.0;
  };
  return std::hypot(derivative(1, 0), derivative(0, 1));
}

}  // namespace

// A bed cannot stand where the infinite-slope factor of safety under the solver's yield criterion
// (the infinite-slope form of its stability test, 3.15) is below 1 at the bed's base (p = rho0 g
// D, D the column's bed depth): cohesion helps less with depth, so the base is the weakest point.
// Reported per zone, with a warning (the solver's local test at a coarse dp need not agree:
// docs/terrain.md, "Bed stability").
void bed_stability(const Lattice& lat, const GenerateOptions& o, const ErosionZone& z,
                   const std::vector<std::pair<size_t, double>>& cols, const std::vector<int32_t>& nbed, BedReport& rep,
                   std::vector<std::string>& warnings) {
  if (o.materials.empty() || o.materials[size_t(z.material)].strength.empty()) return;
  const MaterialInfo& mat = o.materials[size_t(z.material)];
  const rheo::YieldCriterion y{mat.yield_a, mat.yield_k, mat.p_eff};
  rep.min_safety = std::numeric_limits<double>::infinity();
  size_t unstable = 0;
  double slope_unstable = 0;
  for (const auto& [c, d] : cols) {
    if (nbed[c] <= 0) continue;
    const double t = tan_slope(lat, c);
    const double fs = rheo::infinite_slope_safety(y, t, mat.rho0 * o.g * nbed[c] * lat.dp);
    rep.max_slope_deg = std::max(rep.max_slope_deg, std::atan(t) * 180 / M_PI);
    rep.min_safety = std::min(rep.min_safety, fs);
    if (fs < 1) {
      ++unstable;
      slope_unstable = std::max(slope_unstable, std::atan(t) * 180 / M_PI);
    }
  }
  rep.unstable_area = double(unstable) * lat.dp * lat.dp;
  if (unstable == 0) return;
  const long rows = std::lround(rep.max_depth / lat.dp);
  const double share = 100.0 * double(unstable) / double(std::max<size_t>(1, rep.columns));
  warnings.push_back(rep.label + ": " + num(rep.unstable_area) + " m2 of the erosion zone (" + num(std::round(share)) +
                     "% of its bed) is steeper than its material '" + mat.name + "' (" + mat.strength +
                     ") can hold: infinite-slope factor of safety down to " + num(std::round(rep.min_safety * 100) / 100) +
                     " on slopes up to " + num(std::round(slope_unstable * 10) / 10) +
                     " deg. Such a bed should fail with no flow on it; the solver's local stability test may hold "
                     "it at a coarse dp or release it by itself, so what the products count as erosion there is not "
                     "set by the flow" +
                     (rows < 4 ? " (this bed is at most " + std::to_string(rows) + " particle row" + (rows == 1 ? "" : "s") +
                                     " deep: on an infinite slope the solver's test releases a bed that cannot stand "
                                     "only from about 4 rows, and holds a 1-row bed whatever its friction)"
                               : std::string()) +
                     ". Use a stronger material there or leave those slopes out of the zone");
}

void place_beds(const Lattice& lat, const std::vector<ErosionZone>& zones, const GenerateOptions& o,
                const std::vector<int32_t>& st_n, Model& m, std::vector<int32_t>& nbed, std::vector<uint8_t>& bed_mat) {
  const double dp = lat.dp;
  const size_t ncols = lat.ncols;
  auto column = [&](int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) {
    return lat.column(gi, gj, x, y, who, what);
  };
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
    bed_stability(lat, o, z, cols, nbed, rep, m.warnings);
    m.bed += n;
    m.beds.push_back(rep);
  }
}

size_t place_sources(const Lattice& lat, const std::vector<Source>& sources, const GenerateOptions& o,
                     const std::vector<int16_t>& st_owner, const std::vector<uint8_t>& boulder_col, Model& m,
                     std::vector<Col>& fluid_cols) {
  const double dp = lat.dp;
  const size_t ncols = lat.ncols;
  auto column = [&](int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) {
    return lat.column(gi, gj, x, y, who, what);
  };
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
  return nf;
}

}  // namespace sekiryu::terrain::detail
