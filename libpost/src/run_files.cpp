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

ParticleSet read_run_snapshot(const std::string& path, SnapshotMeta* meta) {
  try {
    return read_snapshot(path, meta);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.find(path) != std::string::npos) throw;
    throw InputError(path + ": " + msg);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the snapshot: " + e.what());
  }
}

}  // namespace sekiryu::post
