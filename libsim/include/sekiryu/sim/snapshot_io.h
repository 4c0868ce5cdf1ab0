#pragma once
// HDF5 snapshots: the full particle state (also the checkpoint a run restarts from).
// Writes go to "<path>.tmp" and are renamed into place, so a crash never leaves a
// half-written snapshot under the final name.
#include <string>

#include "sekiryu/sim/particles.h"

namespace sekiryu {

void write_snapshot(const std::string& path, const ParticleSet& p, const SnapshotMeta& meta);
// Throws InputError (file, dataset and what is wrong) on a missing, truncated or
// inconsistent file.
ParticleSet read_snapshot(const std::string& path, SnapshotMeta* meta = nullptr);

}  // namespace sekiryu
