// Particles -> grid: the grid choice and the per-cell binning of one snapshot
// (docs/products.md, "Depth from particles").
#include "sekiryu/post/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sekiryu/sim/scene.h"
#include "sph/kernels.h"

namespace sekiryu::post {

long Grid::index(double x, double y) const {
  const double fc = std::floor((x - geotransform[0]) / geotransform[1]);
  const double fr = std::floor((y - geotransform[3]) / geotransform[5]);
  if (!(fc >= 0 && fr >= 0 && fc < nx && fr < ny)) return -1;
  return long(fr) * nx + long(fc);
}

namespace {

struct Box {
  double x0 = std::numeric_limits<double>::max(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  bool empty() const { return x0 > x1; }
  void add(const Vec3d& p) {
    x0 = std::min(x0, p.x); x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
  }
};

Box extent_of(const ParticleSet& p) {
  Box b, all;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p.pos[i].x) || !std::isfinite(p.pos[i].y)) continue;
    all.add(p.pos[i]);
    if (p.kind[i] != uint8_t(Kind::fluid)) b.add(p.pos[i]);
  }
  return b.empty() ? all : b;
}

// Cells needed from origin o with step d (either sign) to cover [lo, hi]; moves o back by
// whole cells if lo (or hi for d < 0) lies before it.
void cover(double& o, double d, double lo, double hi, int& n) {
  const double first = d > 0 ? lo : hi, last = d > 0 ? hi : lo;
  const double back = std::floor((first - o) / d);
  if (back < 0) o += back * d;
  n = int(std::floor((last - o) / d)) + 1;
}

}  // namespace

Grid make_grid(const ParticleSet& p, double dp, double cell, const std::array<double, 6>* gt,
               const std::string& crs) {
  if (cell < 0 || !std::isfinite(cell)) throw InputError("cell size " + std::to_string(cell) + " m: expected > 0");
  const Box b = extent_of(p);
  if (b.empty()) throw InputError("no particles with finite positions to place a grid on");
  Grid g;
  g.crs = crs;
  if (gt) {
    g.geotransform = *gt;
    if (g.geotransform[2] != 0 || g.geotransform[4] != 0)
      throw InputError("rotated geotransforms (terms 2 and 4 not 0) are not supported");
    if (g.geotransform[1] == 0 || g.geotransform[5] == 0) throw InputError("geotransform with a zero cell size");
    if (cell > 0) {
      g.geotransform[1] = std::copysign(cell, g.geotransform[1]);
      g.geotransform[5] = std::copysign(cell, g.geotransform[5]);
    }
  } else {
    const double c = cell > 0 ? cell : dp;
    if (!(c > 0)) throw InputError("no cell size: the snapshot has no dp and no cell was given");
    // Cell edges half a dp outside the outermost particles: a dp lattice sits at cell centres
    // (cell = dp) or at least never on cell edges (cell = k dp).
    const double e = dp > 0 ? dp / 2 : c / 2;
    g.geotransform = {b.x0 - e, c, 0, b.y1 + e, 0, -c};
  }
  cover(g.geotransform[0], g.geotransform[1], b.x0, b.x1, g.nx);
  cover(g.geotransform[3], g.geotransform[5], b.y0, b.y1, g.ny);
  if (double(g.nx) * g.ny > 4.0e8)
    throw InputError("grid of " + std::to_string(g.nx) + " x " + std::to_string(g.ny) +
                     " cells is too large; choose a larger cell");
  return g;
}

DepthMethod depth_method_from_name(const std::string& name) {
  if (name == "column") return DepthMethod::column;
  if (name == "surface") return DepthMethod::surface;
  throw InputError("unknown depth method '" + name + "'; valid: column, surface");
}

namespace {

// The bed under each point, from a lattice of cell dp (boundary particles of a dp lattice at
// cell centres; coarser, below 5e7 cells, for very large extents): per lattice cell the highest
// boundary particle (x, y, z), the surface dp/2 above it, and a limited (minmod) slope from the
// neighbouring cells' tops, so a plane, sloping or not, is reconstructed exactly and a wall
// beside a cell does not tilt it.
struct BedLattice {
  double x0 = 0, y0 = 0, cell = 1, zref = 0, half = 0;
  long nx = 0, ny = 0;
  std::vector<float> tx, ty, tz;  // top particle, relative to (x0, y0, zref); tz NaN: none
  bool has(long c, long r) const {
    return c >= 0 && r >= 0 && c < nx && r < ny && !std::isnan(tz[size_t(r) * size_t(nx) + size_t(c)]);
  }
  size_t k(long c, long r) const { return size_t(r) * size_t(nx) + size_t(c); }
  // Slope along x (ax = 1) or y from the tops of cell (c, r) and its neighbours, limited.
  double slope(long c, long r, int ax) const {
    const size_t me = k(c, r);
    double s[2];
    int n = 0;
    for (const int d : {-1, 1}) {
      const long cc = c + (ax == 1 ? d : 0), rr = r + (ax == 1 ? 0 : d);
      if (!has(cc, rr)) return 0.0;
      const size_t o = k(cc, rr);
      const double dx = ax == 1 ? double(tx[o]) - tx[me] : double(ty[o]) - ty[me];
      if (std::abs(dx) < 0.25 * cell) return 0.0;
      s[n++] = (double(tz[o]) - tz[me]) / dx;
    }
    if (s[0] * s[1] <= 0) return 0.0;
    return std::abs(s[0]) < std::abs(s[1]) ? s[0] : s[1];
  }
  double at(double x, double y) const {  // NaN where unknown
    const double fc = std::floor((x - x0) / cell), fr = std::floor((y - y0) / cell);
    if (!(fc >= 0 && fr >= 0 && fc < double(nx) && fr < double(ny))) return std::numeric_limits<double>::quiet_NaN();
    const long c = long(fc), r = long(fr);
    const size_t me = k(c, r);
    if (std::isnan(tz[me])) return std::numeric_limits<double>::quiet_NaN();
    return zref + half + tz[me] + slope(c, r, 1) * (x - x0 - tx[me]) + slope(c, r, 2) * (y - y0 - ty[me]);
  }
};

BedLattice bed_lattice(const ParticleSet& p, double dp) {
  BedLattice b;
  Box box;
  double zlo = std::numeric_limits<double>::max();
  auto finite = [&](size_t i) {
    return std::isfinite(p.pos[i].x) && std::isfinite(p.pos[i].y) && std::isfinite(p.pos[i].z);
  };
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] != uint8_t(Kind::fluid) && finite(i)) {
      box.add(p.pos[i]);
      zlo = std::min(zlo, p.pos[i].z);
    }
  if (box.empty()) return b;
  b.cell = dp;
  b.half = dp / 2;
  const double area = (box.x1 - box.x0 + dp) * (box.y1 - box.y0 + dp);
  if (area / (dp * dp) > 5e7) b.cell = std::sqrt(area / 5e7);
  b.x0 = box.x0 - b.cell / 2;
  b.y0 = box.y0 - b.cell / 2;
  b.nx = long(std::floor((box.x1 - b.x0) / b.cell)) + 1;
  b.ny = long(std::floor((box.y1 - b.y0) / b.cell)) + 1;
  b.zref = zlo;
  const size_t n = size_t(b.nx) * size_t(b.ny);
  b.tz.assign(n, std::numeric_limits<float>::quiet_NaN());
  b.tx.assign(n, 0.0f);
  b.ty.assign(n, 0.0f);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == uint8_t(Kind::fluid) || !finite(i)) continue;
    const double x = p.pos[i].x - b.x0, y = p.pos[i].y - b.y0;
    const long c = std::min(b.nx - 1, long(x / b.cell)), r = std::min(b.ny - 1, long(y / b.cell));
    const size_t kk = b.k(c, r);
    const float z = float(p.pos[i].z - zlo);
    if (!(b.tz[kk] >= z)) {  // NaN or lower
      b.tz[kk] = z;
      b.tx[kk] = float(x);
      b.ty[kk] = float(y);
    }
  }
  return b;
}

// The flow fields of CellState: the binned volume, mass and momentum scattered from each cell
// holding fluid over the cells within the smoothing radius (a cell's stencil, normalised).
// Scattered from fluid cells only: a run's flow covers a small part of its terrain.
void smooth_flow(const Grid& grid, const SnapshotMeta& meta, const std::vector<double>& vol,
                 const std::vector<double>& mass, const std::vector<Vec3d>& mom, const std::vector<double>& top_b,
                 double lowest, CellState& s) {
  const double cx = std::abs(grid.geotransform[1]), cy = std::abs(grid.geotransform[5]);
  const double h = meta.h > 0 ? meta.h : std::sqrt(3.0) * meta.dp;
  const double radius = std::max(2.0 * h, 1.5 * std::max(cx, cy));
  const auto kernel = sph::WendlandC2T<double>::make(radius / 2, 2);  // support 2 (radius / 2) = radius
  const long rx = long(std::ceil(radius / cx)), ry = long(std::ceil(radius / cy));
  std::vector<double> w;
  double wsum = 0;
  for (long dr = -ry; dr <= ry; ++dr)
    for (long dc = -rx; dc <= rx; ++dc) {
      const double wi = kernel.w(std::hypot(dc * cx, dr * cy));
      w.push_back(wi);
      wsum += wi;
    }
  for (double& wi : w) wi /= wsum;
  const size_t n = grid.size();
  std::vector<double> sv(n, 0), sm(n, 0);
  std::vector<Vec3d> sp(n, Vec3d{0, 0, 0});
  for (long r = 0; r < grid.ny; ++r)
    for (long c = 0; c < grid.nx; ++c) {
      const size_t k = size_t(r * grid.nx + c);
      if (!(vol[k] > 0)) continue;
      size_t q = 0;
      for (long dr = -ry; dr <= ry; ++dr)
        for (long dc = -rx; dc <= rx; ++dc, ++q) {
          const long rr = r + dr, cc = c + dc;
          if (w[q] <= 0 || rr < 0 || cc < 0 || rr >= grid.ny || cc >= grid.nx) continue;
          const size_t t = size_t(rr * grid.nx + cc);
          sv[t] += w[q] * vol[k];
          sm[t] += w[q] * mass[k];
          sp[t] += mom[k] * w[q];
        }
    }
  s.flow_depth = s.flow_speed = s.flow_density = Raster(grid);
  const double area = grid.cell_area();
  for (size_t k = 0; k < n; ++k) {
    if (top_b[k] == lowest) continue;
    s.flow_depth.v[k] = float(sv[k] / area);
    s.flow_speed.v[k] = sv[k] > 0 ? float(std::sqrt(norm2(sp[k])) / sv[k]) : 0.0f;
    s.flow_density.v[k] = sv[k] > 0 ? float(sm[k] / sv[k]) : 0.0f;
  }
  s.smoothing_radius = radius;
  s.one_particle_depth = meta.dp * meta.dp * meta.dp * w[size_t(ry * (2 * rx + 1) + rx)] / area;
}

}  // namespace

double automatic_flow_threshold(const CellState& s) { return std::max(0.1, 2.0 * s.one_particle_depth); }

CellState bin_particles(const ParticleSet& p, const SnapshotMeta& meta, const Grid& grid, DepthMethod method,
                        const GaugeEos* eos) {
  const size_t n = grid.size();
  const double dp = meta.dp;
  const double lowest = -std::numeric_limits<double>::max();
  std::vector<double> top_b(n, lowest), top_f(n, lowest), vol(n, 0), mass(n, 0);
  std::vector<Vec3d> mom(n, Vec3d{0, 0, 0});  // volume-weighted velocity sum
  const double v0 = dp * dp * dp;
  const auto& gt = grid.geotransform;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3d& x = p.pos[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) continue;
    const long c = grid.index(x.x, x.y);
    if (c < 0) continue;
    if (p.kind[i] != uint8_t(Kind::fluid)) {
      top_b[c] = std::max(top_b[c], x.z);
      continue;
    }
    const double rho = p.rho[i];
    const double vi = (meta.mass > 0 && rho > 0) ? meta.mass / rho : v0;
    const double mi = meta.mass > 0 ? meta.mass : vi * (rho > 0 ? rho : meta.rho0);
    const Vec3d ui = to_double(p.vel[i]);
    top_f[c] = std::max(top_f[c], x.z);
    auto deposit = [&](long cell, double w) {
      vol[cell] += w * vi;
      mass[cell] += w * mi;
      mom[cell] += ui * (w * vi);
    };
    if (method == DepthMethod::surface) {
      deposit(c, 1.0);
      continue;
    }
    // Cloud-in-cell: the particle's volume goes to the 4 nearest cell centres, bilinearly.
    const double fu = (x.x - gt[0]) / gt[1] - 0.5, fv = (x.y - gt[3]) / gt[5] - 0.5;
    const long c0 = long(std::floor(fu)), r0 = long(std::floor(fv));
    const double wu = fu - double(c0), wv = fv - double(r0);
    for (int dr = 0; dr < 2; ++dr)
      for (int dc = 0; dc < 2; ++dc) {
        const long cc = c0 + dc, rr = r0 + dr;
        const double w = (dc ? wu : 1 - wu) * (dr ? wv : 1 - wv);
        if (w > 0 && cc >= 0 && rr >= 0 && cc < grid.nx && rr < grid.ny) deposit(rr * grid.nx + cc, w);
      }
  }
  CellState s;
  s.terrain = s.depth = s.speed = s.density = Raster(grid);
  // Basal pressure: the bottom layer of fluid over the bed, extrapolated hydrostatically to it.
  // With pore pressure: over the same particles and weights, p_w_i and (for the ratio) p_i alone.
  std::vector<double> pb_sum, pb_vol, pw_sum, pp_sum;
  const bool pore = eos && !p.pore_pressure.empty();
  if (pore && p.pore_pressure.size() != p.size())
    throw InputError("snapshot field pore_pressure has " + std::to_string(p.pore_pressure.size()) +
                     " values for " + std::to_string(p.size()) + " particles");
  if (eos) {
    pb_sum.assign(n, 0.0);
    pb_vol.assign(n, 0.0);
    if (pore) {
      pw_sum.assign(n, 0.0);
      pp_sum.assign(n, 0.0);
    }
    const BedLattice bed = bed_lattice(p, dp);
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      const Vec3d& x = p.pos[i];
      if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) continue;
      const long c = grid.index(x.x, x.y);
      if (c < 0 || top_b[c] == lowest) continue;
      double zb = bed.at(x.x, x.y);
      if (std::isnan(zb)) zb = top_b[c] + dp / 2;
      const double above = x.z - zb;
      if (above < -0.5 * dp || above >= dp) continue;
      const double rho = p.rho[i];
      const double vi = (meta.mass > 0 && rho > 0) ? eos->mass_of(p.material[i], meta) / rho : v0;
      const double pi = particle_pressure(p, i, meta, *eos);
      pb_sum[c] += vi * (pi + rho * eos->gravity * std::max(0.0, above));
      pb_vol[c] += vi;
      if (pore) {
        pw_sum[c] += vi * double(p.pore_pressure[i]);
        pp_sum[c] += vi * pi;
      }
    }
    s.pressure = Raster(grid);
    if (pore) s.pore_pressure = s.liquefaction = Raster(grid);
  }
  const double area = grid.cell_area();
  smooth_flow(grid, meta, vol, mass, mom, top_b, lowest, s);
  for (size_t c = 0; c < n; ++c) {
    if (top_b[c] == lowest) continue;  // outside the terrain: nodata
    const double terrain = top_b[c] + dp / 2;
    s.terrain.v[c] = float(terrain);
    if (eos) s.pressure.v[c] = pb_vol[c] > 0 ? float(pb_sum[c] / pb_vol[c]) : 0.0f;
    if (pore) {
      s.pore_pressure.v[c] = pb_vol[c] > 0 ? float(pw_sum[c] / pb_vol[c]) : 0.0f;
      s.liquefaction.v[c] = pp_sum[c] > 0 ? float(pw_sum[c] / pp_sum[c]) : 0.0f;
    }
    if (vol[c] <= 0) {
      s.depth.v[c] = s.speed.v[c] = s.density.v[c] = 0;
      continue;
    }
    const double d = method == DepthMethod::column ? vol[c] / area : std::max(0.0, top_f[c] + dp / 2 - terrain);
    s.depth.v[c] = float(d);
    s.speed.v[c] = float(std::sqrt(norm2(mom[c])) / vol[c]);
    s.density.v[c] = float(mass[c] / vol[c]);
  }
  return s;
}

}  // namespace sekiryu::post
