// Images of a run: particles -> a grid (bin_particles) -> terrain and flow surfaces as triangle meshes.
#include <algorithm>
#include <cmath>
#include <limits>

#include "render_internal.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::post::render {

Rgb ramp(const std::array<Rgb, 9>& map, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (map.size() - 1);
  const size_t i = std::min(size_t(t), map.size() - 2);
  const double f = t - double(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = uint8_t(std::lround(map[i][k] + f * (map[i + 1][k] - map[i][k])));
  return c;
}

Grid render_grid(const ParticleSet& p, const SnapshotMeta& m, int vw, int vh) {
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == uint8_t(Kind::fluid) || !std::isfinite(p.pos[i].x) || !std::isfinite(p.pos[i].y)) continue;
    x0 = std::min(x0, p.pos[i].x); x1 = std::max(x1, p.pos[i].x);
    y0 = std::min(y0, p.pos[i].y); y1 = std::max(y1, p.pos[i].y);
  }
  if (x0 > x1) throw InputError("the snapshot has no boundary particles: no terrain to draw");
  // At least 2 dp: counting noise of a thin layer on a dp grid shows as stripes (products.md).
  const double cell = std::max({2 * m.dp, (x1 - x0 + m.dp) / std::max(vw, 1), (y1 - y0 + m.dp) / std::max(vh, 1)});
  return make_grid(p, m.dp, cell, nullptr, "");
}

Frame bin(const ParticleSet& p, const SnapshotMeta& m, const Grid& g, const RenderOptions& o) {
  const CellState s = bin_particles(p, m, g, DepthMethod::column);
  Frame f;
  f.grid = g;
  f.terrain = s.terrain.v;
  f.depth = s.depth.v;
  f.value.assign(g.size(), 0.f);
  if (o.colour == RenderColour::material) {
    std::vector<std::array<float, kMaxMaterials>> vol;
    std::vector<float> best(g.size(), 0.f);
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      const long c = g.index(p.pos[i].x, p.pos[i].y);
      if (c < 0 || p.material[i] >= kMaxMaterials) continue;
      // Dominant material = the most particles in the cell (equal particle volume dp^3).
      if (vol.empty()) vol.assign(g.size(), std::array<float, kMaxMaterials>{});
      const float v = vol[size_t(c)][p.material[i]] += 1.f;
      if (v > best[size_t(c)]) {
        best[size_t(c)] = v;
        f.value[size_t(c)] = float(p.material[i]);
      }
    }
  } else {
    f.value = o.colour == RenderColour::depth ? s.depth.v : s.speed.v;
  }
  for (size_t c = 0; c < g.size(); ++c)
    if (f.depth[c] != kNodata && f.depth[c] > o.threshold) f.max_value = std::max(f.max_value, double(f.value[c]));
  return f;
}

namespace {

bool valid(float v) { return v != kNodata && std::isfinite(v); }

// Corner heights (nx+1) x (ny+1): the mean of the surrounding cells that have one, so the
// surface is continuous and ends on the terrain at the flow's edge.
std::vector<float> corners(const Grid& g, const std::vector<float>& terrain, const std::vector<float>* depth,
                           double threshold) {
  const int nx = g.nx, ny = g.ny;
  std::vector<float> h(size_t(nx + 1) * (ny + 1), 0.f);
  for (int r = 0; r <= ny; ++r)
    for (int c = 0; c <= nx; ++c) {
      double s = 0;
      int n = 0;
      for (int dr = -1; dr <= 0; ++dr)
        for (int dc = -1; dc <= 0; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= ny || cc >= nx) continue;
          const size_t k = size_t(rr) * nx + cc;
          if (!valid(terrain[k])) continue;
          double z = terrain[k];
          if (depth && valid((*depth)[k]) && (*depth)[k] > threshold) z += (*depth)[k];
          s += z;
          ++n;
        }
      h[size_t(r) * (nx + 1) + c] = n ? float(s / n) : 0.f;
    }
  return h;
}

// Normals of a corner-height field by central differences (x east, y north; row r runs south).
std::array<float, 3> corner_normal(const std::vector<float>& h, int nx1, int ny1, int c, int r, double dx, double dy) {
  auto at = [&](int cc, int rr) { return h[size_t(std::clamp(rr, 0, ny1 - 1)) * nx1 + std::clamp(cc, 0, nx1 - 1)]; };
  const double gx = (at(c + 1, r) - at(c - 1, r)) / (dx * ((c > 0 && c < nx1 - 1) ? 2 : 1));
  const double gy = (at(c, r - 1) - at(c, r + 1)) / (dy * ((r > 0 && r < ny1 - 1) ? 2 : 1));
  const double n = std::sqrt(gx * gx + gy * gy + 1);
  return {float(-gx / n), float(-gy / n), float(1 / n)};
}

}  // namespace

Scene3 build_meshes(const Frame& f, const RenderOptions& o, double range_hi) {
  Scene3 s;
  const Grid& g = f.grid;
  const auto& gt = g.geotransform;
  const double dx = std::abs(gt[1]), dy = std::abs(gt[5]);
  const int nx1 = g.nx + 1, ny1 = g.ny + 1;
  s.cx = gt[0] + 0.5 * g.nx * gt[1];
  s.cy = gt[3] + 0.5 * g.ny * gt[5];
  const std::vector<float> ht = corners(g, f.terrain, nullptr, 0), hf = corners(g, f.terrain, &f.depth, o.threshold);
  double zmin = std::numeric_limits<double>::max(), zmax = -zmin;
  for (size_t k = 0; k < g.size(); ++k)
    if (valid(f.terrain[k])) {
      zmin = std::min(zmin, double(f.terrain[k]));
      zmax = std::max(zmax, double(f.terrain[k]) + (valid(f.depth[k]) ? f.depth[k] : 0.f));
    }
  s.zmin = zmin;
  s.zmax = zmax;
  s.cz = 0.5 * (zmin + zmax);
  auto corner_xyz = [&](int c, int r, float z, std::vector<float>& out) {
    out.push_back(float(gt[0] + c * gt[1] - s.cx));
    out.push_back(float(gt[3] + r * gt[5] - s.cy));
    out.push_back(float(z - s.cz));
  };
  // Terrain: shared corner vertices, two triangles per terrain cell.
  render::Mesh& t = s.terrain;
  t.shade_floor = 0.25f;
  t.xyz.reserve(size_t(nx1) * ny1 * 3);
  for (int r = 0; r < ny1; ++r)
    for (int c = 0; c < nx1; ++c) {
      corner_xyz(c, r, ht[size_t(r) * nx1 + c], t.xyz);
      const auto n = corner_normal(ht, nx1, ny1, c, r, dx, dy);
      t.normal.insert(t.normal.end(), n.begin(), n.end());
      t.rgb.insert(t.rgb.end(), kTerrain.begin(), kTerrain.end());
    }
  render::Mesh& w = s.flow;
  w.shade_floor = 0.6f;  // the colour carries the value: light only modulates it
  const double span = range_hi > o.range_lo ? range_hi - o.range_lo : 1.0;
  auto flowing = [&](size_t k) { return valid(f.terrain[k]) && valid(f.depth[k]) && f.depth[k] > o.threshold; };
  // Depth and speed shade smoothly: each corner takes the mean value of the flowing cells
  // around it (materials stay flat: a mean of two categories means nothing).
  std::vector<float> cv;
  if (o.colour != RenderColour::material) {
    cv.assign(size_t(nx1) * ny1, 0.f);
    for (int r = 0; r < ny1; ++r)
      for (int c = 0; c < nx1; ++c) {
        double sum = 0;
        int n = 0;
        for (int dr = -1; dr <= 0; ++dr)
          for (int dc = -1; dc <= 0; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || cc < 0 || rr >= g.ny || cc >= g.nx) continue;
            const size_t k = size_t(rr) * g.nx + cc;
            if (!flowing(k)) continue;
            sum += f.value[k];
            ++n;
          }
        cv[size_t(r) * nx1 + c] = n ? float(sum / n) : 0.f;
      }
  }
  for (int r = 0; r < g.ny; ++r)
    for (int c = 0; c < g.nx; ++c) {
      const size_t k = size_t(r) * g.nx + c;
      if (!valid(f.terrain[k])) continue;
      const uint32_t a = uint32_t(r * nx1 + c), b = a + 1, d = a + uint32_t(nx1), e = d + 1;
      t.index.insert(t.index.end(), {a, d, b, b, d, e});
      if (!flowing(k)) continue;
      // Own vertices per cell: a material cell is flat; the flow's edge ends at its cells.
      const uint32_t base = uint32_t(w.xyz.size() / 3);
      for (const auto& [cc, rr] : {std::pair{c, r}, {c + 1, r}, {c, r + 1}, {c + 1, r + 1}}) {
        corner_xyz(cc, rr, hf[size_t(rr) * nx1 + cc], w.xyz);
        const auto n = corner_normal(hf, nx1, ny1, cc, rr, dx, dy);
        w.normal.insert(w.normal.end(), n.begin(), n.end());
        const Rgb col = o.colour == RenderColour::material
                            ? kCategories[size_t(f.value[k]) % kCategories.size()]
                            : ramp(o.colour == RenderColour::depth ? kViridis : kPlasma,
                                   (cv[size_t(rr) * nx1 + cc] - o.range_lo) / span);
        w.rgb.insert(w.rgb.end(), col.begin(), col.end());
      }
      w.index.insert(w.index.end(), {base, base + 2, base + 1, base + 1, base + 2, base + 3});
    }
  return s;
}

}  // namespace sekiryu::post::render
