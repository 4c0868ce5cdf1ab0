// Images of a run: the camera, the GL draw, Cairo overlays (title, colour bar, scale, north) and PNG.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "render_internal.h"
#include "sekiryu/post/files.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

namespace render {
namespace {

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

const char* quantity_name(RenderColour c) {
  switch (c) {
    case RenderColour::depth: return "flow depth (m)";
    case RenderColour::speed: return "speed (m/s)";
    default: return "material";
  }
}

}  // namespace

Layout layout(int w, int h) {
  Layout l;
  l.font = std::clamp(std::min(w, h) / 38.0, 8.0, 28.0);
  l.top = int(std::ceil(l.font * 2.0));
  l.bottom = int(std::ceil(l.font * 2.6));
  l.right = std::max(int(std::ceil(l.font * 8.5)), w / 7);
  l.map = {0, l.top, std::max(w - l.right, 1), std::max(h - l.top - l.bottom, 1)};
  return l;
}

namespace {

double nice_length(double target) {
  const double e = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * e <= target) return m * e;
  return e;
}

}  // namespace

std::string fmt(double v, int sig) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", sig, std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

namespace {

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

}  // namespace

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

}  // namespace render

using render::bin;
using render::check;
using render::Frame;
using render::Layout;
using render::layout;
using render::materials_in;
using render::render_frame;
using render::render_grid;
using render::resolved;
using render::from_cairo;
using render::to_cairo;

std::array<double, 2> FrameInfo::to_pixel(double x, double y) const {
  return {viewport[0] + (x - world[0]) / (world[1] - world[0]) * viewport[2],
          viewport[1] + (world[3] - y) / (world[3] - world[2]) * viewport[3]};
}

Image render_state(const ParticleSet& p, const SnapshotMeta& meta, const RenderOptions& ro, FrameInfo* info) {
  check(meta, ro, "render");
  const RenderOptions o = resolved(ro, meta);
  const Layout l = layout(o.width, o.height);
  const Frame f = bin(p, meta, render_grid(p, meta, l.map[2], l.map[3]), o);
  const double hi = o.range_hi > o.range_lo ? o.range_hi : std::max(f.max_value, o.range_lo + 1e-6);
  return render_frame(f, meta, o, hi, std::max(materials_in(p), int(o.material_names.size())), info);
}

void write_png(const std::string& path, const Image& img) {
  const std::string tmp = temp_path(path);
  cairo_surface_t* s = to_cairo(img.rgba, img.width, img.height);
  const cairo_status_t st = cairo_surface_write_to_png(s, tmp.c_str());
  cairo_surface_destroy(s);
  std::error_code ec;
  if (st != CAIRO_STATUS_SUCCESS) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + cairo_status_to_string(st));
  }
  publish(tmp, path);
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

}  // namespace sekiryu::post
