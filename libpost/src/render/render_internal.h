#pragma once
// Private to the renderer: what its three files share. render_surfaces.cpp bins particles onto a
// grid and builds the terrain and flow meshes; render_image.cpp places the camera, draws through GL
// (gl_scene.h) and composes the Cairo overlays; render.cpp reads a run and writes PNGs and MP4s.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gl_scene.h"
#include "sekiryu/post/raster.h"
#include "sekiryu/post/render.h"

namespace sekiryu::post::render {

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

Rgb ramp(const std::array<Rgb, 9>& map, double t);

// The binned frame: per cell terrain, flow depth, the coloured value.
struct Frame {
  Grid grid;
  std::vector<float> terrain;  // kNodata outside
  std::vector<float> depth;
  std::vector<float> value;    // depth, speed, or the dominant material index
  double max_value = 0;
};

// One cell per pixel of the map area at most: finer grids cost time and show nothing more.
Grid render_grid(const ParticleSet& p, const SnapshotMeta& m, int vw, int vh);
Frame bin(const ParticleSet& p, const SnapshotMeta& m, const Grid& g, const RenderOptions& o);

struct Scene3 {
  render::Mesh terrain, flow;
  double cx = 0, cy = 0, cz = 0, zmin = 0, zmax = 0;
};
Scene3 build_meshes(const Frame& f, const RenderOptions& o, double range_hi);

struct Layout {
  int top = 0, bottom = 0, right = 0;  // bands kept free of the map, px
  std::array<int, 4> map{};            // x0, y0 from the top, w, h
  double font = 12;
};
Layout layout(int w, int h);

std::string fmt(double v, int sig = 3);

// The frame through GL and the overlays; range_hi tops the colour bar.
Image render_frame(const Frame& f, const SnapshotMeta& meta, const RenderOptions& o, double range_hi,
                   int materials_present, FrameInfo* info);

void check(const SnapshotMeta& m, const RenderOptions& o, const std::string& what);
// Half a particle layer: any cell the flow covers, without the empty cells between particles.
RenderOptions resolved(RenderOptions o, const SnapshotMeta& m);
int materials_in(const ParticleSet& p);

}  // namespace sekiryu::post::render
