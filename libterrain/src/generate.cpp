// Particles on one xy lattice of cell centres. Per column, from the bottom up: terrain
// boundary layers, erodible bed (replacing the top of the terrain under erosion zones, so the
// bed surface is the DTM surface), a dam or building standing on the surface, source fluid.
// Columns are decided first (counts only); nothing is allocated before the particle limit
// is checked.
#include "sekiryu/terrain/generate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "generate_stages.h"
#include "sekiryu/sim/scene.h"
#include "sph/eos.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace detail {

size_t Lattice::column(int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) const {
  const int64_t i = gi - i0, j = gj - j0;
  if (i < 0 || j < 0 || i >= nxc || j >= nyc || (area && !area->contains(x, y)))
    throw InputError(who + ": the " + what + " reaches outside the computation area" +
                     (area ? " " + area->label() : std::string()) + " at " + at(x, y));
  const size_t c = size_t(j * nxc + i);
  if (std::isnan(zs[c]))
    throw InputError(who + ": the DTM " + dtm.file + " has nodata under the " + what + " at " + at(x, y));
  return c;
}

}  // namespace detail

using namespace detail;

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

Model generate(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& given,
               const std::vector<ErosionZone>& zones, const std::vector<Structure>& structures,
               const std::vector<Boulder>& boulders) {
  const GenerateOptions& o = given;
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
  // The slope of the lattice surface per column (central differences, one-sided at edges).
  std::vector<float> slope(ncols, 0.0f);
  double steepest = 0;
  for (int64_t j = 0; j < nyc; ++j)
    for (int64_t i = 0; i < nxc; ++i) {
      const double z = zs[size_t(j * nxc + i)];
      if (std::isnan(z)) continue;
      auto d = [&](int64_t a0, int64_t b0, int64_t a1, int64_t b1) {
        auto at = [&](int64_t a, int64_t b) {
          return a < 0 || b < 0 || a >= nxc || b >= nyc ? nan : zs[size_t(b * nxc + a)];
        };
        const double lo = at(a0, b0), hi = at(a1, b1);
        if (!std::isnan(lo) && !std::isnan(hi)) return (hi - lo) / (2 * dp);
        if (!std::isnan(hi)) return (hi - z) / dp;
        if (!std::isnan(lo)) return (z - lo) / dp;
        return 0.0;
      };
      const double gx = d(i - 1, j, i + 1, j), gy = d(i, j - 1, i, j + 1);
      slope[size_t(j * nxc + i)] = float(std::atan(std::sqrt(gx * gx + gy * gy)));
      steepest = std::max(steepest, double(slope[size_t(j * nxc + i)]));
    }
  // Layers per column: `layers`, or more where the slope thins them normal to the surface.
  auto layers_at = [&](size_t c) {
    if (o.min_normal_layers <= 0) return o.layers;
    return std::max(o.layers, int(std::ceil(o.min_normal_layers / std::cos(double(slope[c])) - 1e-9)));
  };
  const Lattice lat{dtm, area, dp, i0, j0, nxc, nyc, ncols, zs};

  Model m;
  m.dp = dp;
  m.layers = o.layers;
  m.steepest_slope_deg = steepest * 180 / M_PI;

  // Structures: per column the particle count above the ground and whether only the roof is
  // drawn (inside a building, more than `layers` columns from its walls).
  std::vector<int32_t> st_n(ncols, 0);
  std::vector<int16_t> st_owner(ncols, 0);  // 1 + structure index
  std::vector<uint8_t> roof_only(ncols, 0);
  place_structures(lat, structures, o, m, st_n, st_owner, roof_only);

  // Boulders: lattice points z = surface + k dp (k >= 1) inside the placed mesh, so they keep
  // the lattice's spacing to the terrain, to each other and to the flow.
  std::vector<std::vector<BPoint>> bpoints(boulders.size());
  std::vector<uint8_t> boulder_col(boulders.empty() ? 0 : ncols, 0);
  place_boulders(lat, boulders, st_owner, m, bpoints, boulder_col);

  // Erosion zones: bed particles per column, z = surface - k dp (k = 0 .. n-1), the volume
  // matched per zone as for sources, the count spread in proportion to each column's depth.
  std::vector<int32_t> nbed(ncols, 0);
  std::vector<uint8_t> bed_mat(ncols, 0);
  place_beds(lat, zones, o, st_n, m, nbed, bed_mat);

  // Source columns: (column, particle count, material), volume matched per polygon by
  // spreading the particle count evenly (Bresenham) over the polygon's columns.
  std::vector<Col> fluid_cols;
  const size_t nf = place_sources(lat, sources, o, st_owner, boulder_col, m, fluid_cols);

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
      const int layers = std::min(layers_at(c), 50);
      m.max_layers = std::max(m.max_layers, layers);
      const int32_t n = layers + int32_t(std::floor(drop / dp + 1e-9));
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
