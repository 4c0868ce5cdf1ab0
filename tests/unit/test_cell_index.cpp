// The compact cell index on a field-size domain (issue 34): a 2 km x 2 km terrain with 500 m of
// relief and a small source. A dense grid over its bounding box would hold every cell of the
// valley's air; the index holds each column's occupied run, so its memory follows the terrain
// sheet. Both figures are printed and recorded (test property), and the index must stay below
// 10% of the dense grid. The neighbour sets themselves are checked against brute force in
// kernel_tests (NeighbourReach.*).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sekiryu/sim/engine.h"
#include "support/device_param.h"

namespace sekiryu {
namespace {

// Terrain z(x, y): a 2 km valley falling 500 m, with a V-shaped cross-section and some relief.
double terrain_z(double x, double y) {
  return 500.0 * (1.0 - x / 2000.0) + 0.08 * std::abs(y - 1000.0) + 6.0 * std::sin(x / 37.0) * std::cos(y / 53.0);
}

SEKIRYU_DEVICE_TEST_SUITE(CellIndexField);

TEST_P(CellIndexField, TwoKmTerrainHoldsUnderATenthOfTheDenseGrid) {
  const double dp = 5.0;
  SceneConfig s;
  s.file = "field_cells.yaml";
  s.name = "field_cells";
  s.dimension = 3;
  s.dp = dp;
  s.eos.c0 = 40;
  s.t_end = 1;
  ParticleSet p;
  auto add = [&](Vec3d x, Kind k) {
    p.pos.push_back(x);
    p.vel.push_back({0, 0, 0});
    p.rho.push_back(float(s.eos.rho0));
    p.id.push_back(uint32_t(p.id.size()));
    p.kind.push_back(uint8_t(k));
    p.group.push_back(0);
    p.material.push_back(0);
  };
  const int n = int(2000.0 / dp);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * dp, y = (j + 0.5) * dp, z = terrain_z(x, y);
      for (int l = 0; l < 3; ++l) add({x, y, z - l * dp}, Kind::boundary_fixed);
      if (x > 100 && x < 150 && std::abs(y - 1000) < 25)  // the source: 50 m x 50 m x 20 m
        for (int l = 1; l <= 4; ++l) add({x, y, z + l * dp}, Kind::fluid);
    }
  auto e = make_engine(s, p, device());
  e->step();
  const Engine::CellIndexReport c = e->cell_index();
  const Derived& d = e->derived();
  std::printf("2 km x 2 km x 500 m terrain at dp %g m, %zu particles: %d x %d x %d cells; the index holds %zu cells in "
              "%zu columns, %.3g MB; a dense grid %.4g MB (%.2f%%)\n",
              dp, p.size(), d.ncell[0], d.ncell[1], d.ncell[2], c.cells, c.columns, double(c.bytes) / 1e6,
              c.dense_bytes / 1e6, 100.0 * double(c.bytes) / c.dense_bytes);
  RecordProperty("cell_index_bytes", std::to_string(c.bytes));
  RecordProperty("dense_grid_bytes", std::to_string(c.dense_bytes));
  EXPECT_GT(d.domain_max.z - d.domain_min.z, 500.0);  // the domain spans the relief
  EXPECT_EQ(c.columns, size_t(d.ncell[0]) * size_t(d.ncell[1]));
  EXPECT_GT(c.cells, c.columns / 2);  // the terrain fills most columns
  EXPECT_LT(double(c.bytes), 0.1 * c.dense_bytes);
  EXPECT_LE(c.bytes, e->device_bytes());  // counted in the engine's memory
  // neighbours.activity auto: the terrain is most of the particles, so it is on, and only the
  // terrain under and around the source sweeps.
  EXPECT_TRUE(e->activity());
  EXPECT_LT(double(e->awake()), 0.01 * double(e->size())) << e->awake() << " of " << e->size();
}

}  // namespace
}  // namespace sekiryu
