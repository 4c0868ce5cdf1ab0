// ParaView terrain surface and OpenVDB level set from a synthetic slab on a plane.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "post/synthetic.h"
#include "sekiryu/post/raster.h"
#include "sekiryu/post/vtk_writer.h"
#ifdef SEKIRYU_HAVE_VDB
#include "sekiryu/post/level_set.h"
#endif

namespace sekiryu::post {
namespace {

TEST(Surfaces, TerrainVtpIsTheTriangulatedTopLayer) {
  const Plane pl;  // 60 x 40 cells of dp
  const ParticleSet p = pl.make();
  const SnapshotMeta m = meta_for(pl.dp, 0);
  const Grid g = make_grid(p, pl.dp, 0, nullptr, "");
  ASSERT_EQ(g.nx, 60);
  ASSERT_EQ(g.ny, 40);
  Raster t = bin_particles(p, m, g, DepthMethod::column).terrain;
  t.v[0] = kNodata;  // a hole: the two triangles of the corner block go
  TempDir tmp("vtp");
  const std::string path = (tmp.path / "terrain.vtp").string();
  EXPECT_EQ(write_terrain_vtp(path, t), size_t(2 * 59 * 39 - 2));
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  EXPECT_NE(s.find("NumberOfPoints=\"2399\" NumberOfPolys=\"4600\""), std::string::npos);
  // The top boundary particle is at -dp/2, so the surface is z = 0: every elevation is 0.
  const std::string mark = "encoding=\"raw\">\n   _";
  ASSERT_NE(s.find(mark), std::string::npos);
  const size_t data = s.find(mark) + mark.size();
  uint64_t bytes = 0;
  std::memcpy(&bytes, s.data() + data, 8);
  ASSERT_EQ(bytes, 2399u * 4);
  for (size_t i = 0; i < 2399; ++i) {
    float z;
    std::memcpy(&z, s.data() + data + 8 + 4 * i, 4);
    ASSERT_NEAR(z, 0.0f, 1e-6f);
  }
}

#ifdef SEKIRYU_HAVE_VDB
TEST(Surfaces, LevelSetOfTheSlab) {
  const Plane pl;
  const ParticleSet p = pl.make();
  TempDir tmp("vdb");
  const std::string path = (tmp.path / "flow.vdb").string();
  const LevelSetInfo li = write_flow_level_set(path, p, meta_for(pl.dp, 0));
  EXPECT_EQ(li.particles, p.count(Kind::fluid));
  EXPECT_DOUBLE_EQ(li.voxel, pl.dp / 2);
  // The narrow band (3 voxels each side) hugs the slab's surface: 2 x 1 x 0.5 m box, area
  // 2 (2 + 1 + 0.5 ... ) = 7 m2 -> about 7 / (dp/2)^2 x 6 voxels; within a factor 2.
  const double expect = 7.0 / (0.025 * 0.025) * 6;
  EXPECT_GT(double(li.active_voxels), expect / 2);
  EXPECT_LT(double(li.active_voxels), expect * 2);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(tmp.path / "flow.tmp.vdb"));
}
#endif

}  // namespace
}  // namespace sekiryu::post
