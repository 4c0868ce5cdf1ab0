#pragma once
// Volume time series of a run (docs/products.md, "Volumes"): source material, entrained bed,
// held bed, deposited, by material. Host-only. Particle volume is dp^dimension (the lattice
// volume each particle stands for; m3 in 3-D, m2 per unit width in 2-D).
#include <string>
#include <vector>

#include "sekiryu/post/process.h"
#include "sekiryu/post/table.h"
#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

struct VolumeOptions {
  // Per material index: name and whether it is an erodible bed. Empty: read from the run's scene
  // (SnapshotMeta::scene_file); without a scene every fluid particle counts as source.
  std::vector<std::string> names;
  std::vector<bool> erodible;
  double rest_speed = 0.05;  // m/s; fluid slower than this counts as deposited
};

// One snapshot's row: time_s, fluid_m3, source_m3, entrained_m3, bed_failure_m3, bed_held_m3, moving_m3,
// deposited_m3, left_m3, inflow_m3 (fed by the scene's inlets), then fluid_<name>_m3 and then left_<name>_m3 per material. `columns` names
// them. left: the fluid and held bed of the first snapshot (`initial`, per material, m3:
// mass_volume_by_material) that this one lacks, taken out by outflow; 0 without `initial`.
std::vector<double> volume_row(const ParticleSet& p, const SnapshotMeta& m, const VolumeOptions& o,
                               const std::vector<double>* initial = nullptr);
// Fluid and held bed per material (m3).
std::vector<double> mass_volume_by_material(const ParticleSet& p, const SnapshotMeta& m, const VolumeOptions& o);
std::vector<std::string> volume_columns(const VolumeOptions& o);

// The volume series as a stage of one pass over a run (process.h): a row per snapshot. With no
// names given, the materials come from the first snapshot's run constants, else from the run's
// scene; a warning goes to `warnings` when neither is there (every fluid particle is source).
class VolumeSeries : public Stage {
 public:
  explicit VolumeSeries(VolumeOptions o, std::vector<std::string>* warnings = nullptr);
  void add(size_t k, const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& p) override;
  const Table& table() const { return table_; }

 private:
  VolumeOptions o_;
  std::vector<std::string>* warnings_;
  Table table_;
  std::vector<double> initial_;  // m3 of fluid and held bed per material in the first snapshot
};

// VolumeSeries over every snapshot of a run folder. Throws InputError on no or bad snapshots.
Table volume_series(const std::string& run_dir, VolumeOptions o, std::vector<std::string>* warnings = nullptr);

// Reads the materials (name, erodible) of a scene file into o; false (and a message) if it fails.
// Material names and erodible flags from a snapshot's run constants; false for a snapshot
// written without them.
bool materials_from_meta(const SnapshotMeta& m, VolumeOptions& o);
bool materials_from_scene(const std::string& scene_file, VolumeOptions& o, std::string* why);

}  // namespace sekiryu::post
