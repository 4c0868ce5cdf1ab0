// Particles on one xy lattice of cell centres: terrain boundary columns under the DTM surface,
// source fluid columns above it. Two passes (count, then fill): nothing is allocated before
// the particle limit is checked.
#include "sekiryu/terrain/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sekiryu/sim/scene.h"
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

double target_volume(const Source& s) { return s.volume ? *s.volume : s.shape.area * s.depth.value_or(0.0); }

void check_inputs(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& o) {
  if (!(o.dp > 0) || !std::isfinite(o.dp)) throw InputError("dp = " + num(o.dp) + " m: must be > 0");
  if (o.layers < 1 || o.layers > 50) throw InputError("layers = " + std::to_string(o.layers) + ": allowed [1, 50]");
  if (sources.empty()) throw InputError("no source polygon given (--source)");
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
  }
}

}  // namespace

size_t estimate_particles(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
                          const GenerateOptions& o) {
  const double a = area ? area->area : double(dtm.valid_count()) * dtm.cell_area();
  double n = a / (o.dp * o.dp) * o.layers;
  for (const Source& s : sources) n += target_volume(s) / (o.dp * o.dp * o.dp);
  return n > 1e18 ? size_t(1e18) : size_t(std::ceil(n));
}

Model generate(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& o) {
  check_inputs(dtm, area, sources, o);
  if (const size_t est = estimate_particles(dtm, area, sources, o); est > o.max_particles)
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

  // Surface per lattice column (NaN: outside the area or nodata).
  std::vector<double> zs(size_t(nxc * nyc), nan);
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
  // Boundary particles per column: `layers`, plus enough to close the wall towards a lower
  // neighbour on steep ground (a drop of more than dp between columns).
  std::vector<int32_t> ncol(zs.size(), 0);
  size_t nb = 0;
  for (int64_t j = 0; j < nyc; ++j)
    for (int64_t i = 0; i < nxc; ++i) {
      const double z = zs[size_t(j * nxc + i)];
      if (std::isnan(z)) continue;
      double drop = 0;
      const int64_t di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int q = 0; q < 4; ++q) {
        const int64_t a = i + di[q], b = j + dj[q];
        if (a < 0 || b < 0 || a >= nxc || b >= nyc) continue;
        const double zn = zs[size_t(b * nxc + a)];
        if (!std::isnan(zn)) drop = std::max(drop, z - zn);
      }
      const int32_t n = o.layers + int32_t(std::floor(drop / dp + 1e-9));
      ncol[size_t(j * nxc + i)] = n;
      nb += size_t(n);
    }
  if (nb == 0) throw InputError(dtm.file + ": no lattice column at dp = " + num(dp) + " m holds valid terrain inside the computation area");

  // Source columns: (column, particle count), volume matched per polygon by spreading the
  // particle count evenly (Bresenham) over the polygon's columns.
  struct Col { size_t c; int32_t n; };
  std::vector<Col> fluid_cols;
  std::vector<uint8_t> claimed(zs.size(), 0);
  Model m;
  m.dp = dp;
  size_t nf = 0;
  int32_t nmax = 0;
  for (const Source& s : sources) {
    SourceReport rep;
    rep.label = s.shape.label();
    rep.polygon_area = s.shape.area;
    rep.target_volume = target_volume(s);
    std::vector<size_t> cols;
    const int64_t sj0 = int64_t(std::floor(s.shape.bounds.ymin / dp)) - j0;
    const int64_t sj1 = int64_t(std::ceil(s.shape.bounds.ymax / dp)) - j0;
    for (int64_t j = sj0; j <= sj1; ++j) {
      const double y = (double(j0 + j) + 0.5) * dp;
      for (const auto& [xa, xb] : s.shape.spans(y)) {
        for (int64_t gi = int64_t(std::ceil(xa / dp - 0.5)); (double(gi) + 0.5) * dp < xb; ++gi) {
          const int64_t i = gi - i0;
          const double x = (double(gi) + 0.5) * dp;
          const bool in_grid = i >= 0 && j >= 0 && i < nxc && j < nyc;
          if (!in_grid || (area && !area->contains(x, y)))
            throw InputError(rep.label + ": the source reaches outside the computation area" +
                             (area ? " " + area->label() : std::string()) + " at (" + num(x) + ", " + num(y) + ")");
          const size_t c = size_t(j * nxc + i);
          if (std::isnan(zs[c]))
            throw InputError(rep.label + ": the DTM " + dtm.file + " has nodata under the source at (" + num(x) + ", " +
                             num(y) + ")");
          if (claimed[c]) continue;  // overlapping sources: the first one keeps the column
          claimed[c] = 1;
          cols.push_back(c);
        }
      }
    }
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
      if (k > 0) fluid_cols.push_back({cols[q], k});
      nmax = std::max(nmax, k);
      rep.max_depth = std::max(rep.max_depth, k * dp);
    }
    rep.columns = nc;
    rep.particles = n;
    rep.volume = double(n) * dp * dp * dp;
    rep.mean_depth = double(n) * dp / double(nc);
    nf += n;
    m.sources.push_back(rep);
  }
  const size_t total = nb + nf;
  if (total > o.max_particles) throw InputError(too_many(total, o, dtm.file));
  if (total > size_t(UINT32_MAX)) throw InputError(too_many(total, o, dtm.file + " (ids are 32-bit)"));

  // Fill.
  ParticleSet& p = m.particles;
  p.resize(total);
  m.layer.assign(total, -1);
  size_t at = 0;
  m.terrain_zmin = 1e300; m.terrain_zmax = -1e300;
  m.xmin = m.ymin = 1e300; m.xmax = m.ymax = -1e300;
  auto put = [&](double x, double y, double z, Kind kind, float rho, int16_t layer) {
    p.pos[at] = {x, y, z};
    p.vel[at] = {0, 0, 0};
    p.rho[at] = rho;
    p.id[at] = uint32_t(at);
    p.kind[at] = uint8_t(kind);
    p.group[at] = 0;
    m.layer[at] = layer;
    m.xmin = std::min(m.xmin, x); m.xmax = std::max(m.xmax, x);
    m.ymin = std::min(m.ymin, y); m.ymax = std::max(m.ymax, y);
    ++at;
  };
  for (int64_t j = 0; j < nyc; ++j)
    for (int64_t i = 0; i < nxc; ++i) {
      const size_t c = size_t(j * nxc + i);
      for (int32_t l = 0; l < ncol[c]; ++l) {
        const double z = zs[c] - l * dp;
        put(cx(i), cy(j), z, Kind::boundary_fixed, float(o.rho0), int16_t(std::min<int32_t>(l, INT16_MAX)));
        m.terrain_zmin = std::min(m.terrain_zmin, z);
        m.terrain_zmax = std::max(m.terrain_zmax, z);
      }
    }
  m.max_depth = nmax * dp;
  m.c0 = o.zeta * std::sqrt(o.g * m.max_depth);
  const double b = o.rho0 * m.c0 * m.c0 / o.gamma;
  m.fluid_zmax = -1e300;
  for (const Col& col : fluid_cols) {
    const int64_t i = int64_t(col.c) % nxc, j = int64_t(col.c) / nxc;
    const double surface = zs[col.c] + col.n * dp + 0.5 * dp;  // free surface half a spacing above the top
    for (int32_t k = 1; k <= col.n; ++k) {
      const double z = zs[col.c] + k * dp;
      const double rho = o.rho0 * std::pow(1.0 + o.rho0 * o.g * (surface - z) / b, 1.0 / o.gamma);
      put(cx(i), cy(j), z, Kind::fluid, float(rho), -1);
      m.fluid_zmax = std::max(m.fluid_zmax, z);
    }
  }
  m.boundary = nb;
  m.fluid = nf;
  return m;
}

}  // namespace sekiryu::terrain
