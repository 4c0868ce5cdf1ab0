#pragma once
// What a run folder holds, for every product (host-only, no GDAL).
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

// Snapshots of a run folder (RUN/snapshots/snap_*.h5, or RUN itself if it holds them), sorted.
// Throws InputError if the folder does not exist or holds none.
std::vector<std::string> list_snapshots(const std::string& run_dir);

// The run's scene file as a snapshot records it (SnapshotMeta::scene_file, the path `run` was
// given); where that is not there, RUN/scene.yaml or RUN/<its file name> if one is (a run folder
// moved to another machine, or a relative path read from another folder). Else unchanged.
std::string run_scene_file(const std::string& snapshot_path, const std::string& scene_file);

// read_snapshot, with every failure an InputError that names the snapshot, and scene_file
// resolved by run_scene_file.
ParticleSet read_run_snapshot(const std::string& path, SnapshotMeta* meta);

}  // namespace sekiryu::post
