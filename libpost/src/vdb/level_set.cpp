// Particles -> OpenVDB level set of the flow surface.
#include "sekiryu/post/level_set.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/ParticlesToLevelSet.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "sekiryu/post/files.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::post {
namespace {

// The particle list ParticlesToLevelSet asks for: positions and one radius.
struct FluidList {
  using PosType = openvdb::Vec3R;
  std::vector<openvdb::Vec3R> pos;
  double r = 0;
  size_t size() const { return pos.size(); }
  void getPos(size_t n, openvdb::Vec3R& x) const { x = pos[n]; }
  void getPosRad(size_t n, openvdb::Vec3R& x, openvdb::Real& rad) const {
    x = pos[n];
    rad = r;
  }
};

}  // namespace

LevelSetInfo write_flow_level_set(const std::string& path, const ParticleSet& p, const SnapshotMeta& m, double voxel,
                                  double radius) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  if (voxel <= 0) voxel = m.dp / 2;
  if (radius <= 0) radius = m.dp;
  if (!(voxel > 0) || !(radius > 0)) throw InputError("level set: voxel and radius must be > 0 (dp missing?)");
  FluidList list;
  list.r = radius;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid)) list.pos.emplace_back(p.pos[i].x, p.pos[i].y, p.pos[i].z);
  auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 3.0);
  grid->setName("flow");
  grid->insertMeta("time_s", openvdb::DoubleMetadata(m.time));
  if (!list.pos.empty()) {
    openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
    raster.rasterizeSpheres(list);
    raster.finalize(true);
  }
  LevelSetInfo info{grid->activeVoxelCount(), list.pos.size(), voxel};
  const std::string tmp = temp_path(path);
  try {
    openvdb::io::File file(tmp);
    file.write({grid});
    file.close();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
  publish(tmp, path);
  return info;
}

}  // namespace sekiryu::post
