// Volume time series (docs/products.md, "Volumes").
#include "sekiryu/post/volumes.h"

#include <cmath>
#include <filesystem>

#include "sekiryu/post/run_files.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

std::vector<std::string> volume_columns(const VolumeOptions& o) {
  std::vector<std::string> c = {"time_s",      "fluid_m3",  "source_m3",   "entrained_m3", "bed_failure_m3",
                                "bed_held_m3", "moving_m3", "deposited_m3", "left_m3",   "inflow_m3"};
  const size_t n = std::max<size_t>(o.names.size(), 1);
  auto name = [&](size_t k) { return k < o.names.size() && !o.names[k].empty() ? o.names[k] : "material" + std::to_string(k); };
  for (size_t k = 0; k < n; ++k) c.push_back("fluid_" + name(k) + "_m3");
  for (size_t k = 0; k < n; ++k) c.push_back("left_" + name(k) + "_m3");
  return c;
}

std::vector<double> mass_volume_by_material(const ParticleSet& p, const SnapshotMeta& m, const VolumeOptions& o) {
  const double v = std::pow(m.dp, m.dimension);
  std::vector<double> by(std::max<size_t>(o.names.size(), 1), 0.0);
  for (size_t i = 0; i < p.size(); ++i)
    if ((p.kind[i] == uint8_t(Kind::fluid) || p.kind[i] == uint8_t(Kind::bed)) && p.material[i] < by.size())
      by[p.material[i]] += v;
  return by;
}

std::vector<double> volume_row(const ParticleSet& p, const SnapshotMeta& m, const VolumeOptions& o,
                               const std::vector<double>* initial) {
  const double v = std::pow(m.dp, m.dimension);
  const size_t nmat = std::max<size_t>(o.names.size(), 1);
  double fluid = 0, entrained = 0, failed = 0, bed = 0, moving = 0;
  std::vector<double> by(nmat, 0.0), mass_by(nmat, 0.0);  // fluid; fluid and held bed
  const double rest2 = o.rest_speed * o.rest_speed;
  for (size_t i = 0; i < p.size(); ++i) {
    const uint8_t k = p.kind[i], mat = p.material[i];
    if ((k == uint8_t(Kind::bed) || k == uint8_t(Kind::fluid)) && mat < nmat) mass_by[mat] += v;
    if (k == uint8_t(Kind::bed)) {
      bed += v;
      continue;
    }
    if (k != uint8_t(Kind::fluid)) continue;
    fluid += v;
    // An erodible material's fluid left the bed; its group says how (BedRelease).
    if (mat < o.erodible.size() && o.erodible[mat]) (p.group[i] == uint8_t(BedRelease::failed) ? failed : entrained) += v;
    if (mat < nmat) by[mat] += v;
    if (norm2(to_double(p.vel[i])) >= rest2) moving += v;
  }
  // Particles enter only through inlets (the snapshot's inflow, per material) and leave only by
  // outflow: what the first snapshot held and the inlets fed, less what this one holds, has left.
  std::vector<double> left_by(nmat, 0.0);
  double left = 0, inflow = 0;
  for (size_t k = 0; k < m.inflow.size(); ++k) inflow += m.inflow[k];
  if (initial)
    for (size_t k = 0; k < nmat && k < initial->size(); ++k)
      left += left_by[k] = (*initial)[k] + (k < m.inflow.size() ? m.inflow[k] : 0.0) - mass_by[k];
  std::vector<double> row = {m.time, fluid, fluid - entrained - failed, entrained, failed, bed, moving, fluid - moving, left, inflow};
  row.insert(row.end(), by.begin(), by.end());
  row.insert(row.end(), left_by.begin(), left_by.end());
  return row;
}

bool materials_from_meta(const SnapshotMeta& m, VolumeOptions& o) {
  if (!m.run.present) return false;
  o.names.clear();
  o.erodible.clear();
  for (const MaterialConstants& mat : m.run.materials) {
    o.names.push_back(mat.name);
    o.erodible.push_back(mat.erodible);
  }
  return true;
}

bool materials_from_scene(const std::string& scene_file, VolumeOptions& o, std::string* why) {
  if (scene_file.empty() || !fs::exists(scene_file)) {
    if (why) *why = "the run's scene file '" + scene_file + "' is not there";
    return false;
  }
  try {
    const SceneConfig s = load_scene(scene_file);
    o.names.clear();
    o.erodible.clear();
    for (const auto& mat : s.materials) {
      o.names.push_back(mat.name);
      o.erodible.push_back(mat.erodible);
    }
    return true;
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return false;
  }
}

VolumeSeries::VolumeSeries(VolumeOptions o, std::vector<std::string>* warnings) : o_(std::move(o)), warnings_(warnings) {
  if (!(o_.rest_speed >= 0)) throw InputError("rest speed " + std::to_string(o_.rest_speed) + " m/s: expected >= 0");
  table_.name = "volumes";
}

void VolumeSeries::add(size_t k, const std::string&, const SnapshotMeta& m, const ParticleSet& p) {
  if (k == 0) {
    std::string why;
    if (o_.names.empty() && !materials_from_meta(m, o_) && !materials_from_scene(m.scene_file, o_, &why) && warnings_)
      warnings_->push_back("volumes: " + why + "; no material is taken as erodible (entrained = 0)");
    table_.columns = volume_columns(o_);
    initial_ = mass_volume_by_material(p, m, o_);
  }
  table_.rows.push_back(volume_row(p, m, o_, &initial_));
}

Table volume_series(const std::string& run_dir, VolumeOptions o, std::vector<std::string>* warnings) {
  VolumeSeries v(std::move(o), warnings);
  process_run(run_dir, {&v});
  return v.table();
}

}  // namespace sekiryu::post
