#pragma once
// Particles from a DTM and polygons at spacing dp: terrain boundary layers under the surface
// and source fluid columns above it, on one xy lattice of cell centres ((i + 0.5) dp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/polygons.h"

namespace sekiryu::terrain {

struct Source {
  Polygon shape;
  std::optional<double> depth;   // m
  std::optional<double> volume;  // m3 (wins over depth when both are known)
};

struct GenerateOptions {
  double dp = 0;                 // m
  int layers = 3;                // terrain boundary layers (>= 1)
  double rho0 = 1000, gamma = 7, g = 9.81;
  double zeta = 20;              // c0 = zeta sqrt(g * deepest source column)
  size_t max_particles = 50'000'000;
  double bytes_per_particle = 150;  // memory estimate of the solver (host + device)
};

struct SourceReport {
  std::string label;
  double polygon_area = 0;      // m2
  double target_volume = 0;     // m3: volume attribute, or polygon area x depth
  size_t columns = 0;           // lattice columns inside the polygon
  size_t particles = 0;
  double volume = 0;            // m3: particles x dp^3
  double mean_depth = 0;        // m: particles dp / columns
  double max_depth = 0;         // m: tallest column
};

struct Model {
  ParticleSet particles;        // id order: terrain boundary first, then sources
  std::vector<int16_t> layer;   // per particle: boundary layer (0 = surface), -1 for fluid
  std::vector<SourceReport> sources;
  double dp = 0, c0 = 0;
  size_t boundary = 0, fluid = 0;
  double terrain_zmin = 0, terrain_zmax = 0;   // m, of the boundary particles
  double fluid_zmax = 0;
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;  // all particles
  double max_depth = 0;         // m, deepest source column
};

// Throws InputError: no source, a negative or missing depth, a source that leaves the DTM or
// the computation area or covers nodata (naming the polygon), or more particles than
// max_particles (count and memory in the message, before anything is allocated).
// `area` null: the DTM's valid extent.
Model generate(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
               const GenerateOptions& opt);

// Particles a lattice at dp would need, estimated from areas alone (no sampling).
size_t estimate_particles(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
                          const GenerateOptions& opt);

}  // namespace sekiryu::terrain
