#include "sekiryu/post/run_files.h"

#include <algorithm>
#include <filesystem>

#include "sekiryu/sim/scene.h"  // InputError
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

std::vector<std::string> list_snapshots(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) throw InputError("run folder '" + run_dir + "' does not exist");
  fs::path dir = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(dir)) dir = run_dir;
  std::vector<std::string> snaps;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("snap_", 0) == 0 && e.path().extension() == ".h5")
      snaps.push_back(e.path().string());
  }
  if (snaps.empty()) throw InputError("no snapshots (snap_NNNN.h5) in '" + dir.string() + "'");
  std::sort(snaps.begin(), snaps.end());
  return snaps;
}

std::string run_scene_file(const std::string& snapshot_path, const std::string& scene_file) {
  std::error_code ec;
  if (scene_file.empty() || fs::exists(scene_file, ec)) return scene_file;
  // A run moved to another machine or read from another folder: the scene beside it.
  fs::path dir = fs::path(snapshot_path).parent_path();
  if (dir.filename() == "snapshots") dir = dir.parent_path();
  for (const fs::path& c : {dir / "scene.yaml", dir / fs::path(scene_file).filename()})
    if (fs::is_regular_file(c, ec)) return c.string();
  return scene_file;
}

ParticleSet read_run_snapshot(const std::string& path, SnapshotMeta* meta) {
  try {
    ParticleSet p = read_snapshot(path, meta);
    if (meta) meta->scene_file = run_scene_file(path, meta->scene_file);
    return p;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.find(path) != std::string::npos) throw;
    throw InputError(path + ": " + msg);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the snapshot: " + e.what());
  }
}

}  // namespace sekiryu::post
