#pragma once
// What a run folder holds, for every product (host-only, no GDAL).
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

// Snapshots of a run folder (RUN/snapshots/snap_*.h5, or RUN itself if it holds them), sorted.
// Throws InputError if the folder does not exist or holds none.
std::vector<std::string> list_snapshots(const std::string& run_dir);

// read_snapshot, with every failure an InputError that names the snapshot.
ParticleSet read_run_snapshot(const std::string& path, SnapshotMeta* meta);

}  // namespace sekiryu::post
