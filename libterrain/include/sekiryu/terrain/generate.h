#pragma once
// Particles from a DTM and polygons at spacing dp, on one xy lattice of cell centres
// ((i + 0.5) dp): terrain boundary layers under the surface, erodible bed columns that replace
// the top of the terrain under erosion zones, check dams and buildings standing on the
// surface, and source fluid columns above it.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/mesh.h"
#include "sekiryu/terrain/polygons.h"

namespace sekiryu::terrain {

struct Source {
  Polygon shape;
  std::optional<double> depth;   // m
  std::optional<double> volume;  // m3 (wins over depth when both are known)
  int material = 0;              // index into GenerateOptions::materials
};

// An erosion zone: bed particles from the DTM surface down to the bed depth.
struct ErosionZone {
  Polygon shape;
  std::optional<double> depth;   // m, constant over the zone
  const Dtm* depth_raster = nullptr;  // m, sampled per column where `depth` is not set
  int material = 0;              // must be erodible
};

// A check dam (axis polyline, level crest) or a building (footprint polygon, roof at a height
// above the ground of each column), as fixed boundary particles standing on the terrain.
struct Structure {
  enum class Type { check_dam, building } type = Type::building;
  Polygon footprint;             // building
  Polyline axis;                 // check dam
  double height = 0;             // m: building above ground; dam crest above the lowest ground under it
  std::optional<double> crest_z; // m, absolute crest elevation of a dam (wins over height)
  double thickness = 0;          // m, dam thickness across its axis
  std::string label() const { return type == Type::building ? footprint.label() : axis.label(); }
};

// A boulder: a closed mesh placed (scaled, rotated) with its centroid over (x, y); it rests on
// the terrain (its lowest vertex half a spacing above the ground under it) unless `z` gives the
// centroid's elevation. Until the solver has rigid bodies its particles are fixed boundary;
// the summary carries mass, centre and inertia for the coupling to come.
struct Boulder {
  TriMesh mesh;                  // placed: centroid at (x, y, 0)
  std::optional<double> z;       // m, centroid elevation
  double density = 2650;         // kg/m3
  std::string label;
  double diameter = 0;           // m, scattered boulders: the drawn (bounding) diameter; 0 otherwise
};

struct MaterialInfo {
  MaterialInfo() = default;
  MaterialInfo(std::string n, double r, bool e) : name(std::move(n)), rho0(r), erodible(e) {}
  std::string name;
  double rho0 = 1000;            // kg/m3
  bool erodible = false;
  // The yield criterion tau_y = yield_a p' + yield_k, p' = p_eff p, as the solver applies it
  // (rheo::yield_criterion), for the erosion zones' infinite-slope stability; `strength` names it.
  double yield_a = 0, yield_k = 0, p_eff = 1;
  std::string strength;
};

struct GenerateOptions {
  double dp = 0;                 // m
  int layers = 3;                // terrain boundary layers (>= 1); also building wall and roof thickness
  // > 0: raise each column's terrain layers so that the boundary there is at least this many dp
  // thick normal to the local slope (layers cos theta >= this), for walls that do not stiffen as a
  // particle closes in (walls.pressure: extrapolated). Model::max_layers reports the most used.
  double min_normal_layers = 0;
  double rho0 = 1000, gamma = 7, g = 9.81;  // rho0: boundaries, and the fluid without materials
  double zeta = 20;              // c0 = zeta sqrt(g * deepest source + bed column)
  std::vector<MaterialInfo> materials;  // empty: one phase of rho0
  size_t max_particles = 50'000'000;
  double bytes_per_particle = 150;  // memory estimate of the solver (host + device)
};

struct SourceReport {
  std::string label;
  std::string material;
  double polygon_area = 0;      // m2
  double target_volume = 0;     // m3: volume attribute, or polygon area x depth
  size_t columns = 0;           // lattice columns inside the polygon
  size_t particles = 0;
  double volume = 0;            // m3: particles x dp^3
  double mean_depth = 0;        // m: particles dp / columns
  double max_depth = 0;         // m: tallest column
};

struct BedReport {
  std::string label;
  std::string material;
  double polygon_area = 0;      // m2
  double mean_depth = 0;        // m, target depth averaged over the zone's columns
  double target_volume = 0;     // m3: polygon area x mean depth, less what structures cover
  size_t columns = 0;           // lattice columns holding bed
  size_t structure_columns = 0; // columns of the zone under a dam or building (no bed there)
  size_t particles = 0;
  double volume = 0;            // m3: particles x dp^3
  double max_depth = 0;         // m: deepest column
  // Infinite-slope stability under the solver's own test (docs/terrain.md, "Bed stability"):
  // the bed area whose factor of safety is below 1 (it fails by itself, with no flow on it),
  // the steepest bed column and the lowest factor of safety (infinity: nothing to fail).
  double unstable_area = 0;     // m2
  double max_slope_deg = 0;
  double min_safety = std::numeric_limits<double>::quiet_NaN();  // NaN: not checked
};

struct StructureReport {
  std::string label;
  std::string type;             // "check_dam" or "building"
  size_t columns = 0;
  size_t particles = 0;
  double height = 0;            // m, requested
  double crest_z = 0;           // m, dams: crest elevation used
  double effective_thickness = 0;  // m, dams: the band of columns drawn (>= dp / sqrt 2 so it has no gap)
  double top_z = 0;             // m, highest particle
};

struct BoulderReport {
  std::string label, mesh;
  double diameter = 0;          // m, scattered boulders (0: placed by a point)
  size_t particles = 0, first = 0;  // particle ids [first, first + particles)
  double mesh_volume = 0, particle_volume = 0;  // m3
  double mass = 0;              // kg, density x mesh volume
  std::array<double, 3> centre{};       // m, of the placed mesh
  std::array<double, 9> inertia{};      // kg m2, about the centre (row-major)
};

struct Model {
  ParticleSet particles;        // id order: terrain boundary, structures, bed, sources
  std::vector<int16_t> layer;   // per particle: terrain layer (0 = top of the terrain boundary), -1 otherwise
  std::vector<SourceReport> sources;
  std::vector<BedReport> beds;
  std::vector<StructureReport> structures;
  std::vector<BoulderReport> boulders;
  double dp = 0, c0 = 0;
  int layers = 0;                 // GenerateOptions::layers
  int max_layers = 0;             // the most terrain layers of a column (raised on slopes: min_normal_layers)
  double steepest_slope_deg = 0;  // of the lattice surface in the computation area
  size_t boundary = 0, fluid = 0, bed = 0, moving = 0;  // boundary: fixed, structures included
  size_t structure = 0;         // of `boundary`: dam and building particles
  size_t boulder = 0;           // of `boundary`: boulder particles
  double terrain_zmin = 0, terrain_zmax = 0;   // m, of the boundary particles (structures included)
  double fluid_zmax = 0;
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;  // all particles
  double max_depth = 0;         // m, deepest source + bed column (sets c0)
  std::vector<std::string> warnings;  // e.g. an erosion zone steeper than its material holds
};

// Throws InputError: no source, a negative or missing depth, a source or zone that leaves the
// DTM or the computation area or covers nodata (naming the polygon), a source on a structure,
// an erosion zone whose material is not erodible, overlapping boulders or a boulder on a source
// or structure, or more particles than max_particles (count
// and memory in the message, before anything is allocated). `area` null: the DTM's valid extent.
Model generate(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
               const GenerateOptions& opt, const std::vector<ErosionZone>& zones = {},
               const std::vector<Structure>& structures = {}, const std::vector<Boulder>& boulders = {});

// Particles a lattice at dp would need, estimated from areas alone (no sampling).
size_t estimate_particles(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
                          const GenerateOptions& opt, const std::vector<ErosionZone>& zones = {});

// Tait density of a phase of reference density rho0 under `pressure` (Pa), with the solver's
// per-phase B = rho0 c0^2 / gamma: the initial densities then start the run at rest.
double tait_density(double rho0, double pressure, double c0, double gamma);

}  // namespace sekiryu::terrain
