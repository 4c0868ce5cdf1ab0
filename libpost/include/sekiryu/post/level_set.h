#pragma once
// OpenVDB narrow-band level set of the flow surface from fluid particles (docs/products.md,
// "ParaView and OpenVDB"). Built with SEKIRYU_VDB (SEKIRYU_HAVE_VDB is defined then).
#include <string>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

struct LevelSetInfo {
  size_t active_voxels = 0;
  size_t particles = 0;
  double voxel = 0;  // m
};

// A sphere of radius `radius` (default dp) around every fluid particle, rasterised with
// openvdb::tools::ParticlesToLevelSet into a grid "flow" of voxel `voxel` (default dp / 2),
// half-width 3 voxels; written to path (temporary name, renamed).
LevelSetInfo write_flow_level_set(const std::string& path, const ParticleSet& p, const SnapshotMeta& m,
                                  double voxel = 0, double radius = 0);

}  // namespace sekiryu::post
