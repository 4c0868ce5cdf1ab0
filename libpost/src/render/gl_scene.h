#pragma once
// The GL half of the renderer: triangle meshes with per-vertex colour and normal, drawn with a
// hillshade-style light into an off-screen framebuffer. Internal to libpost's render target.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sekiryu::post::render {

struct Mesh {
  std::vector<float> xyz;     // 3 per vertex, world minus the scene centre
  std::vector<float> normal;  // 3 per vertex
  std::vector<uint8_t> rgb;   // 3 per vertex
  std::vector<uint32_t> index;
  float shade_floor = 0.3f;   // colour x (floor + (1 - floor) max(0, n.l)): hillshade strength
};

struct DrawCall {
  int width = 0, height = 0;          // framebuffer, px
  std::array<int, 4> viewport{};      // x0, y0 from the bottom, w, h
  std::array<float, 16> mvp{};        // column-major
  std::array<float, 3> light{};       // unit vector towards the sun
  std::array<uint8_t, 3> background{};
  std::vector<const Mesh*> meshes;    // drawn in order; the first is pushed back (polygon offset)
};

// RGBA, row 0 at the top. Throws std::runtime_error when no context can be made.
std::vector<uint8_t> draw(const DrawCall& call);
std::string device_name();

}  // namespace sekiryu::post::render
