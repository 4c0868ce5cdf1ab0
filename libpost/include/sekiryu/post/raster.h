#pragma once
// Map rasters from particles: a north-up grid with its GDAL geotransform and CRS (a value
// type, never a bare float* with bounds), and flow depth binned from one particle state.
// The method is written up in docs/products.md. No GDAL types here; writers live in
// src/geo/ and are declared in export.h.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/post/eos.h"
#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

inline constexpr float kNodata = -9999.0f;

// A raster grid: GDAL geotransform (x0, dx, rx, y0, ry, dy; rx = ry = 0), size, and CRS
// (WKT; empty = a local engineering CRS, written without a CRS). Pixel-is-area: cell (c, r)
// covers x0 + [c, c+1) dx, y0 + [r, r+1) dy.
struct Grid {
  std::array<double, 6> geotransform{0, 1, 0, 0, 0, -1};
  int nx = 0, ny = 0;
  std::string crs;

  double cell_area() const { return std::abs(geotransform[1] * geotransform[5]); }
  // Cell index (r * nx + c) holding (x, y), or -1 outside the grid.
  long index(double x, double y) const;
  size_t size() const { return size_t(nx) * size_t(ny); }
};

struct Raster {
  Grid grid;
  std::vector<float> v;  // row-major, row 0 at y0; kNodata where undefined
  // Written as the GeoTIFF's metadata (how the values were made: method, threshold, smoothing).
  std::vector<std::pair<std::string, std::string>> tags;

  Raster() = default;
  explicit Raster(const Grid& g, float fill = kNodata) : grid(g), v(g.size(), fill) {}
};

// The grid products go on.
// - With a geotransform (the scene's georef): that origin and cell (cell > 0 replaces dx and
//   |dy|, keeping the origin), grown to cover `p`'s boundary particles (all particles if there
//   are none). If particles lie before the origin, the origin moves back by whole cells.
// - Without: cell (default dp) with particles of a dp lattice at cell centres, covering them.
// Throws InputError on a rotated geotransform or a non-positive cell.
Grid make_grid(const ParticleSet& p, double dp, double cell, const std::array<double, 6>* geotransform,
               const std::string& crs);

enum class DepthMethod {
  column,   // depth = sum of fluid volumes m/rho in the cell's column / cell area (default)
  surface,  // depth = (highest fluid z + dp/2) - (highest boundary z + dp/2)
};
// "column" / "surface"; throws InputError listing both on another name.
DepthMethod depth_method_from_name(const std::string& name);

// What one particle state gives on a grid, per cell. Cells without boundary particles
// (outside the terrain) are kNodata in every field; terrain cells without fluid have depth 0.
struct CellState {
  Raster terrain;   // m, highest boundary particle z + dp/2
  Raster depth;     // m, flow depth (method above)
  Raster speed;     // m/s, |volume-weighted mean fluid velocity| in the column; 0 without fluid
  Raster density;   // kg/m3, fluid mass / fluid volume in the column; 0 without fluid
  // Pa, basal (bed-level) pressure, only when bin_particles gets an EOS (else empty): over the
  // fluid particles of the cell in the bottom layer (0 <= z - bed < dp, bed = the terrain under
  // the particle on a dp lattice), volume-weighted mean of p_i + rho_i |g| (z_i - bed);
  // 0 without such particles (docs/products.md, "Maximum pressure").
  Raster pressure;
  // Pa, basal pore-water pressure, only with an EOS and a snapshot carrying `pore_pressure`
  // (else empty): over the same bottom-layer particles and volume weights as `pressure`, the
  // volume-weighted mean of the particles' own p_w_i, not extrapolated to the bed; 0 without such
  // particles (docs/products.md, "Maximum pore pressure and liquefaction ratio").
  Raster pore_pressure;
  // Liquefaction ratio p_w / p (dimensionless), with `pore_pressure`: over the same particles,
  // sum V_i p_w_i / sum V_i p_i (the SPH total pressure at the particles, neither extrapolated,
  // so that both sides are taken at the same level); 0 where that total is <= 0 or without such
  // particles. 1 in a free liquid (its p_w is its own pressure); above 1 where p_w exceeds p.
  Raster liquefaction;
  // What counts as flow, robust to single particles (docs/products.md, "What counts as flow"):
  // the column's fluid volume, mass and momentum smoothed over the grid with a 2-D Wendland C2
  // kernel of radius smoothing_radius (2h, at least 1.5 cells), weights normalised to 1 so that
  // volume is conserved. flow_depth = smoothed volume / cell area; flow_speed and flow_density
  // are the smoothed momentum and mass over the smoothed volume (0 without fluid).
  Raster flow_depth, flow_speed, flow_density;
  double smoothing_radius = 0;    // m
  double one_particle_depth = 0;  // m: the largest flow_depth one isolated particle (dp^3) gives
};

// The flow threshold (m) when none is given: 0.1 m, or two isolated particles' worth of smoothed
// depth (2 one_particle_depth) where that is more, so that no single particle counts as flow.
double automatic_flow_threshold(const CellState& s);

// Bins one snapshot; rho0 gives each particle's volume m/rho when mass is 0 (volume dp^3).
// With `eos`, also the basal pressure, and where `p` carries `pore_pressure` the basal pore
// pressure and the liquefaction ratio. Throws InputError when `pore_pressure` is neither empty
// nor one value per particle.
CellState bin_particles(const ParticleSet& p, const SnapshotMeta& meta, const Grid& grid, DepthMethod method,
                        const GaugeEos* eos = nullptr);

}  // namespace sekiryu::post
