#pragma once
// Gauges from a run's snapshots (docs/products.md, "Gauges"): point gauges (pressure,
// velocity, flow depth) and wall-force gauges (force of the fluid on the boundary particles
// in a box). Host-only, no GDAL. Works for 2-D (x-z plane) and 3-D snapshots.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/post/eos.h"  // GaugeEos: c0, gamma, materials
#include "sekiryu/post/process.h"
#include "sekiryu/post/table.h"
#include "sekiryu/post/volumes.h"
#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"  // GaugeConfig
#include "sekiryu/sim/vec.h"

namespace sekiryu::post {

struct PointGauge {
  std::string name;
  double x = 0, y = 0, z = 0;  // m; 2-D snapshots ignore y
};

// Force on the boundary particles (fixed or moving) inside [min, max] (inclusive), along
// `normal` (normalised here; points from the fluid into the wall).
struct WallForceGauge {
  std::string name;
  Vec3d min{}, max{};
  Vec3d normal{1, 0, 0};
};

// Discharge through a plane: the plane through `point` with unit `normal` (positive discharge
// along it), limited to the box [min, max] (default: unbounded).
struct SectionGauge {
  std::string name;
  Vec3d point{}, normal{1, 0, 0};
  Vec3d min{-1e300, -1e300, -1e300}, max{1e300, 1e300, 1e300};
};

struct PointReading {
  double pressure = 0;     // Pa; 0 with no fluid (or held bed) particle within 2h
  // Pa: the pore pressure, interpolated like the pressure: the transported field where the run
  // has one (materials[].pore_pressure: each particle's p_w, a free liquid's own pressure, 0 for
  // a dry material), else the saturated-mixture estimate p_w = p rho_w / rho_sat (3.16) of
  // saturated materials and 0 for dry ones.
  double pore_pressure = 0;
  Vec3d velocity{};        // m/s
  double depth = 0;        // m; 0 with no fluid in the column, NaN with fluid but no bed below
  int neighbours = 0;      // fluid particles within 2h
};

struct WallReading {
  double force = 0;          // N (3-D) or N/m (2-D, per unit width) along the normal
  // The same from the solver's pressure pair force: the sum over the box's boundary particles b
  // and the fluid a within 2h of m_a m_b (p_a + p_b) / (rho_a rho_b) grad_a W_ab, along the
  // normal: the force the fluid's momentum equation puts on these particles (viscosity left out).
  double pair_force = 0;
  double mean_pressure = 0;  // Pa, over the boundary particles in the box
  int particles = 0;         // boundary particles in the box
};

// Shepard-normalised SPH interpolation (Wendland C2, support 2h, volume mass/rho) of pressure,
// pore pressure and velocity over fluid and held bed particles (rho0 and mass per material);
// flow depth from the particle column at (x, y).
PointReading evaluate(const PointGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                      const GaugeEos& eos);
// DBC approximation: each boundary particle in the box carries p(rho_b) over dp^(dim-1).
WallReading evaluate(const WallForceGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                     const GaugeEos& eos);

// The pressure map of a wall gauge: one patch per dp x dp of the wall face (per dp of its length
// in 2-D). The boundary particles in the box are grouped by their position across the normal
// (tangent coordinates / dp); a patch's face point is its fluid-facing particle (smallest
// x . normal) moved dp/2 against the normal, onto the wall surface the particles stand for.
struct WallPatch {
  long i = 0, j = 0;         // patch index along the face's two tangents (j = 0 in 2-D)
  Vec3d face{};              // m, the patch's point on the wall surface
  // Pa: Shepard interpolation of the fluid pressure at `face` (as a point gauge; 0 without fluid
  // within 2h): the pressure the fluid next to the wall has.
  double pressure = 0;
  // Pa: the pair force (WallReading::pair_force) on the patch's boundary particles, every layer
  // in the box, along the normal / dp^(dim-1).
  double pair_pressure = 0;
  int particles = 0;         // boundary particles of the patch in the box
};
std::vector<WallPatch> wall_pressure_map(const WallForceGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                                         const GaugeEos& eos);

// Two estimates (docs/products.md, "Gauges"):
// - flux: the instantaneous sum over fluid particles within dp/2 of the plane (in the box) of
//   V_i (v_i . n) / dp, V_i = mass / rho_i; mass_flux the same with the mass;
// - crossing: the signed volume of fluid particles (matched by id) that crossed the plane
//   between the previous snapshot and this one, / the time between them. It conserves volume
//   exactly (summed over a run it is the volume that passed) but averages over the interval.
struct SectionReading {
  double flux = 0;       // m3/s (m2/s per unit width in 2-D)
  double mass_flux = 0;  // kg/s (kg/s/m in 2-D)
  double crossing = 0;   // m3/s; NaN for the first snapshot
  int in_slab = 0;       // fluid particles within dp/2 of the plane
  int crossed = 0;       // net particles that crossed since the previous snapshot
};
// With `eos`, each particle's volume is its material's mass over its density (without: the
// snapshot's uniform mass, right for one phase only).
SectionReading evaluate(const SectionGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                        const ParticleSet* previous, double previous_time, const GaugeEos* eos = nullptr);

struct GaugeSet {
  std::vector<PointGauge> points;
  std::vector<WallForceGauge> walls;
  std::vector<SectionGauge> sections;
  bool empty() const { return points.empty() && walls.empty() && sections.empty(); }
};

// The gauges of a scene (SceneConfig::gauges, read and checked by the scene reader).
GaugeSet gauge_set(const std::vector<GaugeConfig>& gauges);
// The scene file's top-level `gauges:` list (docs/scene.md, "gauges"), read by the scene's gauge
// reader; an empty set when the scene has none. Throws InputError naming file, line, key and value.
GaugeSet load_gauges(const std::string& scene_file);
// The same from a scene's text (a snapshot's RunConstants::scene_text); `file` names it in messages.
GaugeSet parse_gauges(const std::string& yaml_text, const std::string& file);
// A run's gauges, checked against its domain, and its EOS: from the first snapshot's run
// constants (SnapshotMeta::run), or for a snapshot written without them from the run's scene
// file. Throws InputError naming the snapshot where neither is there.
struct RunGauges {
  GaugeSet set;
  GaugeEos eos;
};
RunGauges run_gauges(const std::string& snapshot, const SnapshotMeta& meta, const ParticleSet& first);

struct GaugeOutput {
  bool h5 = false;         // also OUT/gauges.h5, a group per gauge (the CSV columns)
  // Per wall gauge also OUT/gauges_<name>_pressure_map.csv and .vtp: per patch of the wall face
  // (wall_pressure_map) the peak over the snapshots of both pressures and the time of each peak.
  bool wall_maps = false;
};

// The gauge series as a stage of one pass over a run (process.h): a row per gauge per snapshot,
// the wall maps' peaks, then write() for the files write_gauges describes. Throws InputError on
// an empty or duplicate gauge name or c0 <= 0 (construction), or a snapshot without h, dp, mass
// or rho0 (add).
class GaugeSeries : public Stage {
 public:
  GaugeSeries(const GaugeSet& gauges, const GaugeEos& eos, const GaugeOutput& output);
  void add(size_t k, const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& p) override;
  // Stages every file, renames all into place once all are written; returns the final paths.
  std::vector<std::string> write(const std::string& out_dir) const;

 private:
  struct Peak {
    WallPatch w;
    double p, tp, pp, tpp;
    Peak();
  };
  GaugeSet gauges_;
  GaugeEos eos_;
  GaugeOutput output_;
  std::vector<Table> tables_;
  std::vector<std::map<std::pair<long, long>, Peak>> peaks_;
  ParticleSet prev_;
  double prev_time_ = 0;
};

// Reads every snapshot of a run folder (RUN/snapshots/snap_*.h5, or RUN itself if it holds
// them; sorted by name) and writes OUT/gauges_<name>.csv per gauge (time + one column per
// quantity). Every file is written to a temporary name; all are renamed into place only after
// every snapshot was read and every file written. Throws InputError on no snapshots, a bad
// snapshot, an empty or duplicate gauge name, or c0 <= 0 (before any file is created).
// Returns the final paths.
std::vector<std::string> write_gauges(const std::string& run_dir, const std::string& out_dir,
                                      const GaugeSet& gauges, const GaugeEos& eos, const GaugeOutput& out = {});

// The gauges a run's scene declares, written as above with HDF5: reads the scene of the first
// snapshot (SnapshotMeta::scene_file), derives c0 and the domain as the solver does and checks
// every gauge lies inside. Returns the files (none when the scene declares no gauges).
std::vector<std::string> write_scene_gauges(const std::string& run_dir, const std::string& out_dir);

// `sekiryu gauges`: the scene's gauges (as write_scene_gauges) and the volume series
// (OUT/volumes.csv, volumes.h5) from one pass over the run's snapshots. Nothing is written
// until every snapshot was read; the files are renamed into place together. Returns the files.
std::vector<std::string> write_run_series(const std::string& run_dir, const std::string& out_dir,
                                          const VolumeOptions& volumes, std::vector<std::string>* warnings = nullptr);

}  // namespace sekiryu::post
