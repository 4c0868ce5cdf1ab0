// Images of a run (docs/products.md, "Images"): particles -> a grid (bin_particles) -> terrain
// and flow surfaces -> GL -> Cairo overlays -> PNG; a series -> MP4 through ffmpeg.
#include "sekiryu/post/render.h"

#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "gl_scene.h"
#include "sekiryu/post/raster.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

RenderColour render_colour_from_name(const std::string& n) {
  if (n == "depth") return RenderColour::depth;
  if (n == "speed") return RenderColour::speed;
  if (n == "material") return RenderColour::material;
  throw InputError("unknown colour '" + n + "'; valid: depth, speed, material");
}
RenderView render_view_from_name(const std::string& n) {
  if (n == "map") return RenderView::map;
  if (n == "oblique") return RenderView::oblique;
  throw InputError("unknown view '" + n + "'; valid: map, oblique");
}
std::array<int, 2> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw InputError("size '" + s + "': expected WxH with 16..8192 pixels each, e.g. 1280x960");
  return {w, h};
}

std::array<double, 2> FrameInfo::to_pixel(double x, double y) const {
  return {viewport[0] + (x - world[0]) / (world[1] - world[0]) * viewport[2],
          viewport[1] + (world[3] - y) / (world[3] - world[2]) * viewport[3]};
}

namespace {

using Rgb = std::array<uint8_t, 3>;

// Perceptually uniform maps (matplotlib's viridis and plasma, 9 stops): every stop is far from
// grey, so flow pixels stay distinguishable from the grey hillshade at any value.
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84}, {71, 44, 122}, {59, 81, 139}, {44, 113, 142}, {33, 144, 141},
                                          {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}}};
constexpr std::array<Rgb, 9> kPlasma = {{{13, 8, 135}, {84, 2, 163}, {139, 10, 165}, {185, 50, 137}, {219, 92, 104},
                                         {244, 136, 73}, {254, 188, 43}, {244, 237, 39}, {240, 249, 33}}};
constexpr std::array<Rgb, 8> kCategories = {{{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                             {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {188, 189, 34}}};
constexpr Rgb kTerrain = {208, 208, 208};
constexpr Rgb kBackground = {250, 250, 250};

Rgb ramp(const std::array<Rgb, 9>& map, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (map.size() - 1);
  const size_t i = std::min(size_t(t), map.size() - 2);
  const double f = t - double(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = uint8_t(std::lround(map[i][k] + f * (map[i + 1][k] - map[i][k])));
  return c;
}

const char* quantity_name(RenderColour c) {
  switch (c) {
    case RenderColour::depth: return "flow depth (m)";
    case RenderColour::speed: return "speed (m/s)";
    default: return "material";
  }
}

// The binned frame: per cell terrain, flow depth, the coloured value.
struct Frame {
  Grid grid;
  std::vector<float> terrain;  // kNodata outside
  std::vector<float> depth;
  std::vector<float> value;    // depth, speed, or the dominant material index
  double max_value = 0;
};

// One cell per pixel of the map area at most: finer grids cost time and show nothing more.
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

struct Scene3 {
  render::Mesh terrain, flow;
  double cx = 0, cy = 0, cz = 0, zmin = 0, zmax = 0;
};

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

using Mat4 = std::array<float, 16>;  // column-major

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += double(a[k * 4 + r]) * b[c * 4 + k];
      m[c * 4 + r] = float(s);
    }
  return m;
}

struct Layout {
  int top = 0, bottom = 0, right = 0;  // bands kept free of the map, px
  std::array<int, 4> map{};            // x0, y0 from the top, w, h
  double font = 12;
};

Layout layout(int w, int h) {
  Layout l;
  l.font = std::clamp(std::min(w, h) / 38.0, 8.0, 28.0);
  l.top = int(std::ceil(l.font * 2.0));
  l.bottom = int(std::ceil(l.font * 2.6));
  l.right = std::max(int(std::ceil(l.font * 8.5)), w / 7);
  l.map = {0, l.top, std::max(w - l.right, 1), std::max(h - l.top - l.bottom, 1)};
  return l;
}

double nice_length(double target) {
  const double e = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * e <= target) return m * e;
  return e;
}

std::string fmt(double v, int sig = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", sig, std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

struct Overlay {
  const RenderOptions* o;
  const SnapshotMeta* meta;
  double range_hi = 1;
  int materials_present = 1;
  double metres_per_px = 0;          // map view scale; 0: no scale bar (oblique)
  double north_angle = 0;            // rad, screen angle of north from "up", clockwise
};

void text(cairo_t* cr, double x, double y, const std::string& s, double align = 0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void draw_overlays(cairo_surface_t* surf, int w, int h, const Layout& l, const Overlay& ov) {
  cairo_t* cr = cairo_create(surf);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, l.font);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  // Time label and title in the top band.
  char tl[96];
  std::snprintf(tl, sizeof tl, "t = %.2f s", ov.meta->time);
  text(cr, l.font * 0.6, l.font * 1.35, tl);
  text(cr, l.map[2] - l.font * 0.6, l.font * 1.35, ov.meta->scene + " - " + quantity_name(ov.o->colour), 1.0);
  // Colour bar in the right band, under the north arrow.
  const double bx = l.map[2] + l.font * 0.8, bw = l.font * 1.2;
  const double arrow_h = l.font * 4.5;
  const double by0 = l.top + arrow_h + l.font * 1.6, by1 = h - l.bottom;
  cairo_set_line_width(cr, 1.0);
  if (ov.o->colour == RenderColour::material) {
    const double sh = std::min(l.font * 1.5, (by1 - by0) / std::max(ov.materials_present, 1));
    for (int k = 0; k < ov.materials_present; ++k) {
      const Rgb c = kCategories[size_t(k) % kCategories.size()];
      cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
      cairo_rectangle(cr, bx, by0 + k * sh, bw, sh * 0.8);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      const std::string name = size_t(k) < ov.o->material_names.size() ? ov.o->material_names[size_t(k)]
                                                                       : "material " + std::to_string(k);
      text(cr, bx + bw + l.font * 0.4, by0 + k * sh + sh * 0.4 + l.font * 0.35, name);
    }
  } else {
    const auto& map = ov.o->colour == RenderColour::depth ? kViridis : kPlasma;
    const int steps = std::max(int(by1 - by0), 2);
    for (int i = 0; i < steps; ++i) {
      const Rgb c = ramp(map, 1.0 - double(i) / (steps - 1));
      cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
      cairo_rectangle(cr, bx, by0 + i, bw, 1.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_rectangle(cr, bx + 0.5, by0 + 0.5, bw, by1 - by0);
    cairo_stroke(cr);
    for (int k = 0; k <= 4; ++k) {
      const double v = ov.o->range_lo + (ov.range_hi - ov.o->range_lo) * k / 4.0;
      const double y = by1 - (by1 - by0) * k / 4.0;
      cairo_move_to(cr, bx + bw, y);
      cairo_line_to(cr, bx + bw + l.font * 0.3, y);
      cairo_stroke(cr);
      text(cr, bx + bw + l.font * 0.45, y + l.font * 0.35, fmt(v));
    }
    text(cr, bx - l.font * 0.3, by0 - l.font * 0.5, quantity_name(ov.o->colour));
  }
  // North arrow at the top of the right band, turned to where north points on screen.
  const double ax = l.map[2] + (w - l.map[2]) * 0.5, ay = l.top + arrow_h * 0.55;
  cairo_save(cr);
  cairo_translate(cr, ax, ay);
  cairo_rotate(cr, ov.north_angle);
  const double a = arrow_h * 0.35;
  cairo_move_to(cr, 0, -a);
  cairo_line_to(cr, a * 0.45, a);
  cairo_line_to(cr, 0, a * 0.55);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_move_to(cr, 0, -a);
  cairo_line_to(cr, -a * 0.45, a);
  cairo_line_to(cr, 0, a * 0.55);
  cairo_close_path(cr);
  cairo_stroke(cr);
  text(cr, 0, -a - l.font * 0.3, "N", 0.5);
  cairo_restore(cr);
  // Scale bar in the bottom band (map view only: an oblique view has no single scale).
  const double sy = h - l.bottom + l.font * 1.1;
  if (ov.metres_per_px > 0) {
    const double len = nice_length(ov.metres_per_px * l.map[2] * 0.25), px = len / ov.metres_per_px;
    const double sx = l.font * 0.8;
    cairo_rectangle(cr, sx, sy, px / 2, l.font * 0.45);
    cairo_fill(cr);
    cairo_rectangle(cr, sx + 0.5, sy + 0.5, px, l.font * 0.45);
    cairo_stroke(cr);
    const std::string label = len >= 1000 ? fmt(len / 1000) + " km" : fmt(len) + " m";
    text(cr, sx + px + l.font * 0.5, sy + l.font * 0.5, label);
  } else {
    text(cr, l.font * 0.8, sy + l.font * 0.5, "oblique view (no scale)");
  }
  cairo_destroy(cr);
}

// RGBA (GL) <-> Cairo's native-endian premultiplied ARGB32 (opaque here).
cairo_surface_t* to_cairo(const std::vector<uint8_t>& rgba, int w, int h) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_surface_flush(s);
  unsigned char* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
      const uint32_t v = 0xff000000u | uint32_t(p[0]) << 16 | uint32_t(p[1]) << 8 | uint32_t(p[2]);
      std::memcpy(d + size_t(y) * stride + size_t(x) * 4, &v, 4);
    }
  cairo_surface_mark_dirty(s);
  return s;
}

Image from_cairo(cairo_surface_t* s) {
  cairo_surface_flush(s);
  Image img;
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  img.rgba.resize(size_t(img.width) * img.height * 4);
  const unsigned char* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      uint32_t v;
      std::memcpy(&v, d + size_t(y) * stride + size_t(x) * 4, 4);
      uint8_t* p = &img.rgba[(size_t(y) * img.width + x) * 4];
      p[0] = uint8_t(v >> 16); p[1] = uint8_t(v >> 8); p[2] = uint8_t(v); p[3] = 255;
    }
  return img;
}

Image render_frame(const Frame& f, const SnapshotMeta& meta, const RenderOptions& o, double range_hi,
                   int materials_present, FrameInfo* info) {
  const Layout l = layout(o.width, o.height);
  const Scene3 s = build_meshes(f, o, range_hi);
  const auto& gt = f.grid.geotransform;
  const double ex = f.grid.nx * std::abs(gt[1]), ey = f.grid.ny * std::abs(gt[5]);
  render::DrawCall call;
  call.width = o.width;
  call.height = o.height;
  call.viewport = {l.map[0], o.height - l.map[1] - l.map[3], l.map[2], l.map[3]};
  call.background = kBackground;
  // Sun from the north-west at 45 degrees, the cartographic hillshade convention.
  call.light = {float(-0.5), float(0.5), float(std::sqrt(0.5))};
  call.meshes = {&s.terrain, &s.flow};
  Overlay ov{&o, &meta, range_hi, materials_present, 0, 0};
  const double zr = std::max(0.5 * (s.zmax - s.zmin), 1e-3) * 1.2 + 1.0;
  if (o.view == RenderView::map) {
    // Orthographic, north up, equal scale in x and y, the grid fitted with a 3% margin.
    const double scale = std::min(l.map[2] / ex, l.map[3] / ey) / 1.06;  // px per m
    const double wx = l.map[2] / scale, wy = l.map[3] / scale;
    Mat4 m{};
    m[0] = float(2 / wx);
    m[5] = float(2 / wy);
    m[10] = float(-1 / zr);  // higher is nearer
    m[15] = 1;
    call.mvp = m;
    ov.metres_per_px = 1 / scale;
    if (info) {
      info->world = {s.cx - wx / 2, s.cx + wx / 2, s.cy - wy / 2, s.cy + wy / 2};
      info->viewport = l.map;
    }
  } else {
    // Perspective from the south-south-west, 35 degrees up, the scene's bounding sphere fitted.
    const double az = 200 * M_PI / 180, el = 35 * M_PI / 180, fov = 30 * M_PI / 180;
    // The bounding sphere is loose for a flat box: 0.8 of it still keeps the corners in view.
    const double radius = 0.5 * std::sqrt(ex * ex + ey * ey + (s.zmax - s.zmin) * (s.zmax - s.zmin)) * 0.8;
    const double aspect = double(l.map[2]) / l.map[3];
    const double dist = radius / std::sin(0.5 * fov * std::min(1.0, aspect));
    const double fx = -std::sin(az) * std::cos(el), fy = -std::cos(az) * std::cos(el), fz = -std::sin(el);
    const double ex_ = -fx * dist, ey_ = -fy * dist, ez_ = -fz * dist;  // eye, scene centre at 0
    // Right = f x up(0,0,1), then the true up.
    double rx = fy, ry = -fx, rz = 0;
    const double rn = std::sqrt(rx * rx + ry * ry);
    rx /= rn; ry /= rn;
    const double ux = ry * fz - rz * fy, uy = rz * fx - rx * fz, uz = rx * fy - ry * fx;
    Mat4 v{};
    v[0] = float(rx); v[4] = float(ry); v[8] = float(rz);
    v[1] = float(ux); v[5] = float(uy); v[9] = float(uz);
    v[2] = float(-fx); v[6] = float(-fy); v[10] = float(-fz);
    v[12] = float(-(rx * ex_ + ry * ey_ + rz * ez_));
    v[13] = float(-(ux * ex_ + uy * ey_ + uz * ez_));
    v[14] = float(fx * ex_ + fy * ey_ + fz * ez_);
    v[15] = 1;
    const double n = std::max(dist - radius * 2, dist * 1e-3), fr = dist + radius * 2;
    const double t = 1 / std::tan(0.5 * fov);
    Mat4 pm{};
    pm[0] = float(t / aspect);
    pm[5] = float(t);
    pm[10] = float(-(fr + n) / (fr - n));
    pm[11] = -1;
    pm[14] = float(-2 * fr * n / (fr - n));
    call.mvp = mul(pm, v);
    // North on screen: the projected +y axis at the centre.
    ov.north_angle = std::atan2(ry, uy);
    if (info) info->viewport = l.map;
  }
  if (info) info->cell = std::abs(gt[1]);
  const std::vector<uint8_t> px = render::draw(call);
  cairo_surface_t* surf = to_cairo(px, o.width, o.height);
  draw_overlays(surf, o.width, o.height, l, ov);
  Image img = from_cairo(surf);
  cairo_surface_destroy(surf);
  return img;
}

void check(const SnapshotMeta& m, const RenderOptions& o, const std::string& what) {
  if (m.dimension != 3)
    throw InputError(what + ": a " + std::to_string(m.dimension) + "-D run has no map images (3-D only)");
  if (!(m.dp > 0)) throw InputError(what + ": snapshot without dp");
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw InputError("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) + ": 16..8192 each");
  if (!std::isfinite(o.threshold)) throw InputError("render threshold: not a number");
}

// Half a particle layer: any cell the flow covers, without the empty cells between particles.
RenderOptions resolved(RenderOptions o, const SnapshotMeta& m) {
  if (o.threshold < 0) o.threshold = 0.5 * m.dp;
  return o;
}

int materials_in(const ParticleSet& p) {
  int n = 1;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid)) n = std::max(n, int(p.material[i]) + 1);
  return n;
}

}  // namespace

Image render_state(const ParticleSet& p, const SnapshotMeta& meta, const RenderOptions& ro, FrameInfo* info) {
  check(meta, ro, "render");
  const RenderOptions o = resolved(ro, meta);
  const Layout l = layout(o.width, o.height);
  const Frame f = bin(p, meta, render_grid(p, meta, l.map[2], l.map[3]), o);
  const double hi = o.range_hi > o.range_lo ? o.range_hi : std::max(f.max_value, o.range_lo + 1e-6);
  return render_frame(f, meta, o, hi, std::max(materials_in(p), int(o.material_names.size())), info);
}

void write_png(const std::string& path, const Image& img) {
  const fs::path p(path);
  const std::string tmp = (p.parent_path() / (p.stem().string() + ".tmp.png")).string();
  cairo_surface_t* s = to_cairo(img.rgba, img.width, img.height);
  const cairo_status_t st = cairo_surface_write_to_png(s, tmp.c_str());
  cairo_surface_destroy(s);
  std::error_code ec;
  if (st != CAIRO_STATUS_SUCCESS) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + cairo_status_to_string(st));
  }
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

Image read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(s));
    cairo_surface_destroy(s);
    throw std::runtime_error("cannot read " + path + ": " + why);
  }
  Image img = from_cairo(s);
  cairo_surface_destroy(s);
  return img;
}

std::string render_device() { return render::device_name(); }

namespace {

std::string find_on_path(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path f = fs::path(dir) / exe;
    if (::access(f.c_str(), X_OK) == 0) return f.string();
  }
  return "";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// "12" -> the snapshot whose file name number is 12; "first", "last".
std::vector<std::string> select(const std::vector<std::string>& snaps, const RenderRunOptions& o) {
  if (o.all) return snaps;
  if (o.snapshots.empty()) return {snaps.back()};
  std::vector<std::string> out;
  for (const auto& s : o.snapshots) {
    if (s == "last") { out.push_back(snaps.back()); continue; }
    if (s == "first") { out.push_back(snaps.front()); continue; }
    char* end = nullptr;
    const long n = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || n < 0)
      throw InputError("--snapshot '" + s + "': expected a snapshot number (NNNN of snap_NNNN.h5), first or last");
    bool found = false;
    for (const auto& f : snaps) {
      const std::string stem = fs::path(f).stem().string();  // snap_NNNN
      if (std::strtol(stem.c_str() + 5, nullptr, 10) == n) {
        out.push_back(f);
        found = true;
        break;
      }
    }
    if (!found)
      throw InputError("--snapshot " + s + ": no snapshot numbered " + s + " among the run's " + std::to_string(snaps.size()) +
                       " snapshots (" + fs::path(snaps.front()).filename().string() + " .. " +
                       fs::path(snaps.back()).filename().string() + ")");
  }
  return out;
}


}  // namespace

RenderRunResult render_run(const std::string& run_dir, const RenderRunOptions& ro) {
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a) { return std::chrono::duration<double>(clock::now() - a).count(); };
  RenderRunResult res;
  auto warn = [&](const std::string& w) {
    res.warnings.push_back(w);
    if (ro.warning) ro.warning(w);
  };
  auto log = [&](const std::string& s) { if (ro.log) ro.log(s); };
  if (ro.fps < 1 || ro.fps > 120) throw InputError("--fps " + std::to_string(ro.fps) + ": expected 1..120");
  const std::vector<std::string> chosen = select(list_snapshots(run_dir), ro);
  RenderOptions o = ro.render;
  const Layout l = layout(o.width, o.height);

  // Pass 1: read every chosen snapshot (a bad one fails before anything is written), fix the
  // grid on the first and the colour range over all, so a series shares one colour bar.
  auto t0 = clock::now();
  Grid grid;
  double hi = 0;
  int mats = 1;
  SnapshotMeta first;
  ParticleSet kept;  // a single frame is read once
  for (size_t k = 0; k < chosen.size(); ++k) {
    SnapshotMeta m;
    ParticleSet p = read_run_snapshot(chosen[k], &m);
    check(m, o, chosen[k]);
    if (k == 0) {
      grid = render_grid(p, m, l.map[2], l.map[3]);
      first = m;
      o = resolved(o, m);
    }
    mats = std::max(mats, materials_in(p));
    if (o.range_hi <= o.range_lo && o.colour != RenderColour::material) hi = std::max(hi, bin(p, m, grid, o).max_value);
    if (chosen.size() == 1) kept = std::move(p);
  }
  if (o.material_names.empty() && first.run.present) {
    for (const MaterialConstants& mat : first.run.materials) o.material_names.push_back(mat.name);
  } else if (o.material_names.empty() && !first.scene_file.empty() && fs::exists(first.scene_file)) {
    try {
      for (const auto& mat : load_scene(first.scene_file).materials) o.material_names.push_back(mat.name);
    } catch (const std::exception& e) {
      warn(std::string("material names: the run's scene does not load (") + e.what() + ")");
    }
  }
  mats = std::max(mats, int(o.material_names.size()));
  if (o.range_hi > o.range_lo) hi = o.range_hi;
  else if (!(hi > o.range_lo)) hi = o.range_lo + (o.colour == RenderColour::depth ? std::max(first.dp, 1e-3) : 1.0);
  res.seconds_read += secs(t0);
  res.device = render_device();
  log("rendering " + std::to_string(chosen.size()) + " snapshot(s) on " + res.device + ", grid " +
      std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " cells of " + fmt(std::abs(grid.geotransform[1]), 4) +
      " m, colour range " + fmt(o.range_lo) + " .. " + fmt(hi));

  const fs::path out = ro.out_dir.empty() ? fs::path(run_dir) / "images" : fs::path(ro.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("cannot create the output folder '" + out.string() + "': " + ec.message());
  const std::string tag = std::string(o.view == RenderView::map ? "map" : "oblique") + "_" +
                          (o.colour == RenderColour::depth ? "depth" : o.colour == RenderColour::speed ? "speed" : "material");
  std::vector<std::pair<std::string, std::string>> staged;  // tmp, final
  try {
    for (size_t k = 0; k < chosen.size(); ++k) {
      auto tr = clock::now();
      SnapshotMeta m = first;
      ParticleSet p = chosen.size() == 1 ? std::move(kept) : read_run_snapshot(chosen[k], &m);
      res.seconds_read += secs(tr);
      auto tb = clock::now();
      const Frame f = bin(p, m, grid, o);
      const Image img = render_frame(f, m, o, hi, mats, nullptr);
      res.seconds_render += secs(tb);
      auto tw = clock::now();
      const std::string name = fs::path(chosen[k]).stem().string() + "_" + tag;
      const std::string final_path = (out / (name + ".png")).string();
      // write_png renames at once; frames here are staged under .tmp until all are done.
      const std::string tmp = (out / (name + ".part.png")).string();
      write_png(tmp, img);
      staged.emplace_back(tmp, final_path);
      res.seconds_write += secs(tw);
      log("  " + final_path + " (t = " + fmt(m.time, 4) + " s)");
    }
    for (const auto& [tmp, path] : staged) {
      fs::rename(tmp, path, ec);
      if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
      res.images.push_back(path);
    }
  } catch (...) {
    for (const auto& [tmp, path] : staged) fs::remove(tmp, ec);
    throw;
  }
  if (res.images.size() > 1 && ro.movie) {
    const std::string ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty()) {
      warn("ffmpeg is not on PATH: no MP4 made (the PNG frames are in " + out.string() + ")");
    } else {
      auto tm = clock::now();
      const std::string list = (out / (tag + ".frames.txt")).string(), movie = (out / (tag + ".mp4")).string(),
                        tmp = (out / (tag + ".tmp.mp4")).string();
      {
        std::ofstream lf(list);
        for (const auto& f : res.images) lf << "file " << shell_quote(fs::absolute(f).string()) << "\nduration " << 1.0 / ro.fps << "\n";
        lf << "file " << shell_quote(fs::absolute(res.images.back()).string()) << "\n";  // concat drops the last duration
      }
      // H.264 wants even sizes and yuv420p for players; mpeg4 if this ffmpeg lacks libx264.
      int rc = -1;
      for (const char* codec : {"libx264", "mpeg4"}) {
        const std::string cmd = shell_quote(ffmpeg) + " -loglevel error -y -f concat -safe 0 -i " + shell_quote(list) +
                                " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2,format=yuv420p' -r " + std::to_string(ro.fps) +
                                " -c:v " + codec + " " + shell_quote(tmp) + " </dev/null";
        rc = std::system(cmd.c_str());
        if (rc == 0) break;
      }
      fs::remove(list, ec);
      if (rc == 0) {
        fs::rename(tmp, movie, ec);
        if (!ec) res.movie = movie;
      } else {
        fs::remove(tmp, ec);
        warn("ffmpeg failed (exit " + std::to_string(rc) + "): no MP4 made");
      }
      res.seconds_write += secs(tm);
    }
  }
  return res;
}

}  // namespace sekiryu::post
