// Neighbour search (cell keys, the compact cell index, counting sort, cell ranges, the
// (2 reach + 1)^d candidate cells) against brute force: random particles, many exactly on cell
// faces, with and without periodicity; and terrain-shaped sets (a sheet a few layers thick
// following a rough surface, a flow on it, particles flung high above, columns left empty),
// where the index must hold only the occupied run of each column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <set>
#include <utility>

#include <omp.h>

#include "engine/backend_cpu.h"
#include "engine/cell_index.h"
#include "engine/passes.h"

namespace sekiryu::detail {
namespace {

struct Cloud {
  std::vector<double> x, y, z;
  std::vector<Vec3f> vel;
  std::vector<float> rho;
  std::vector<uint32_t> id;
  std::vector<uint8_t> kind, group;
  void add(double px, double py, double pz) {
    x.push_back(px); y.push_back(py); z.push_back(pz);
    vel.push_back({0, 0, 0}); rho.push_back(1000); id.push_back(uint32_t(id.size())); kind.push_back(0); group.push_back(0);
  }
  size_t size() const { return x.size(); }
  ParticlesView view() {
    return {x.data(), y.data(), z.data(), vel.data(), rho.data(), id.data(), kind.data(), group.data(), nullptr, nullptr};
  }
};

GridView grid(int dim, int reach, double h, int nx, int ny, int nz) {
  const double cell = 2 * h / reach;
  GridView g{};
  g.ox = -0.3; g.oy = dim == 3 ? -0.2 : -h; g.oz = 0.1;
  g.nx = nx; g.ny = dim == 3 ? ny : 1; g.nz = nz;
  g.reach = reach;
  g.cx = cell; g.cy = dim == 3 ? cell : 2 * h; g.cz = cell;
  g.lx = g.nx * g.cx; g.ly = g.ny * g.cy; g.lz = g.nz * g.cz;
  return g;
}

struct Indexed {
  uint32_t cells = 0;  // cells the index holds
  size_t pairs = 0;
};

// Runs the engine's pipeline (KeyPass, CellIndex::compact, sort, CellIndex::build) on the cloud
// and compares every particle's neighbours within 2h with brute force.
Indexed check(Cloud& c, GridView g, double h) {
  const uint32_t n = uint32_t(c.size());
  std::vector<uint32_t> key(n), iz(n), perm(n);
  CpuBackend be;
  CellIndex<CpuBackend> index(g.ncols(), uint32_t(g.nz));
  CpuBackend::for_each(n, KeyPass{c.view(), g, key.data(), iz.data()});
  const uint32_t ncells = index.compact(be, n, key.data(), iz.data());
  be.sort(key.data(), perm.data(), n, ncells);
  EXPECT_LT(key[n - 1], ncells) << "no particle here is outside the grid";
  index.build(key.data(), n);
  index.attach(g);
  Cloud s = c;
  for (uint32_t i = 0; i < n; ++i) {
    s.x[i] = c.x[perm[i]]; s.y[i] = c.y[perm[i]]; s.z[i] = c.z[perm[i]]; s.id[i] = c.id[perm[i]];
  }
  const float r2max = float(4 * h * h);
  std::set<std::pair<uint32_t, uint32_t>> found, brute;
  for (uint32_t i = 0; i < n; ++i) {
    int ix, iy, jz;
    cell_of(g, s.x[i], s.y[i], s.z[i], ix, iy, jz);
    auto f = [&](uint32_t j) {
      if (j == i) return;
      const Vec3f r = g.diff(s.x[i], s.y[i], s.z[i], s.x[j], s.y[j], s.z[j]);
      if (norm2(r) < r2max) {
        EXPECT_TRUE(found.insert({s.id[i], s.id[j]}).second) << "pair visited twice";
      }
    };
    for_each_candidate(g, ix, iy, jz, f);
  }
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double dx = c.x[i] - c.x[j], dy = c.y[i] - c.y[j], dz = c.z[i] - c.z[j];
      if (g.px) dx -= g.lx * std::floor(dx / g.lx + 0.5);
      if (g.py) dy -= g.ly * std::floor(dy / g.ly + 0.5);
      if (g.pz) dz -= g.lz * std::floor(dz / g.lz + 0.5);
      if (float(dx * dx + dy * dy + dz * dz) < r2max) brute.insert({c.id[i], c.id[j]});
    }
  EXPECT_GT(brute.size(), size_t(n));  // the test has substance
  std::vector<std::pair<uint32_t, uint32_t>> missing, extra;
  std::set_difference(brute.begin(), brute.end(), found.begin(), found.end(), std::back_inserter(missing));
  std::set_difference(found.begin(), found.end(), brute.begin(), brute.end(), std::back_inserter(extra));
  for (size_t k = 0; k < std::min<size_t>(missing.size(), 10); ++k) {
    const auto [i, j] = missing[k];
    ADD_FAILURE() << "missed pair " << i << "-" << j << " at (" << c.x[i] << ", " << c.y[i] << ", " << c.z[i] << ") and ("
                  << c.x[j] << ", " << c.y[j] << ", " << c.z[j] << ")";
  }
  EXPECT_TRUE(missing.empty()) << missing.size() << " pairs missed";
  EXPECT_TRUE(extra.empty()) << extra.size() << " pairs found that are not neighbours";
  return {ncells, brute.size()};
}

void random_cloud(int dim, bool periodic_x, bool periodic_z, uint32_t seed, int reach) {
  const double h = 0.05, cell = 2 * h / reach;
  GridView g = grid(dim, reach, h, 7 * reach, 5 * reach, 6 * reach);
  g.px = periodic_x;
  g.pz = periodic_z;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud c;
  for (uint32_t i = 0; i < 900; ++i) {
    double px = g.ox + u(rng) * g.lx, py = dim == 3 ? g.oy + u(rng) * g.ly : 0.0, pz = g.oz + u(rng) * g.lz;
    if (i % 3 == 0) px = g.ox + std::floor(u(rng) * g.nx) * cell;  // on a cell face
    if (i % 5 == 0) pz = g.oz + std::floor(u(rng) * g.nz) * cell;
    if (dim == 3 && i % 7 == 0) py = g.oy + std::floor(u(rng) * g.ny) * cell;
    c.add(px, py, pz);
  }
  // Pairs exactly at the support radius: |r| = 2h is outside (W = 0 there).
  c.x[0] = g.ox + 3 * cell; c.x[1] = c.x[0] + 2 * h; c.y[1] = c.y[0]; c.z[1] = c.z[0];
  check(c, g, h);
}

// A rough surface z = f(x, y) over most of the grid's columns, `layers` particles deep below
// it, a flow two particles thick on part of it, single particles flung far above (so some
// columns span empty cells), and a strip of columns with nothing at all.
void terrain_cloud(int dim, int reach, uint32_t seed, bool periodic_x) {
  const double h = 0.05, dp = h / 1.3;
  const int nz = 40 * reach;
  GridView g = grid(dim, reach, h, 12 * reach, 8 * reach, nz);
  g.px = periodic_x;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto surface = [&](double x, double y) {
    return g.oz + 0.35 * g.lz + 0.25 * (x - g.ox) + 0.08 * std::sin(9 * x) + (dim == 3 ? 0.05 * std::cos(7 * y) : 0.0);
  };
  Cloud c;
  const int mx = int(std::floor(g.lx / dp)), my = dim == 3 ? int(std::floor(g.ly / dp)) : 1;
  for (int i = 0; i < mx; ++i)
    for (int j = 0; j < my; ++j) {
      const double x = g.ox + (i + 0.5) * dp, y = dim == 3 ? g.oy + (j + 0.5) * dp : 0.0;
      if (x > g.ox + 0.7 * g.lx && x < g.ox + 0.8 * g.lx) continue;  // empty columns
      const double zs = surface(x, y);
      for (int l = 0; l < 3; ++l) c.add(x, y, zs - l * dp);
      if (x < g.ox + 0.4 * g.lx)  // the flow, jittered
        for (int l = 1; l <= 2; ++l) c.add(x + 0.3 * dp * (u(rng) - 0.5), y, zs + l * dp + 0.2 * dp * u(rng));
    }
  for (int k = 0; k < 6; ++k)  // flung particles, in pairs so that they have neighbours
    c.add(g.ox + u(rng) * g.lx, dim == 3 ? g.oy + u(rng) * g.ly : 0.0, g.oz + (0.8 + 0.19 * u(rng)) * g.lz);
  const size_t n = c.size();
  for (size_t k = n - 6; k < n; k += 2) c.add(c.x[k] + 0.5 * h, c.y[k], c.z[k] + 0.5 * h);
  const Indexed r = check(c, g, h);
  // The index holds each column's run from its lowest to its highest occupied cell, no more.
  std::vector<int> lo(g.ncols(), g.nz), hi(g.ncols(), -1);
  for (size_t i = 0; i < c.size(); ++i) {
    int ix, iy, iz;
    cell_of(g, c.x[i], c.y[i], c.z[i], ix, iy, iz);
    const uint32_t col = g.column(ix, iy);
    lo[col] = std::min(lo[col], iz);
    hi[col] = std::max(hi[col], iz);
  }
  uint32_t runs = 0;
  for (uint32_t col = 0; col < g.ncols(); ++col) runs += hi[col] >= lo[col] ? uint32_t(hi[col] - lo[col] + 1) : 0u;
  EXPECT_EQ(r.cells, runs);
  // The sheet and its flow are a few cells thick: most of the dense grid's cells are not held.
  const double dense = double(g.nx) * g.ny * g.nz;
  EXPECT_LT(r.cells, 0.35 * dense) << r.cells << " of " << dense << " cells";
}

class NeighbourReach : public ::testing::TestWithParam<int> {};
// The thread policy (issue 39): a loop below CpuBackend::kSerialBelow items runs on the calling
// thread alone whatever OMP_NUM_THREADS says; a larger one on the team.
struct TeamSize {
  int* most;
  void operator()(uint32_t) const {
#pragma omp critical
    *most = std::max(*most, omp_get_num_threads());
  }
};
struct TeamSizeOf {
  int operator()(uint32_t) const { return omp_get_num_threads(); }
};
struct MaxInt {
  int operator()(int a, int b) const { return std::max(a, b); }
};
TEST(CpuBackendThreads, SmallLoopsRunOnOneThread) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  int small = 0, large = 0;
  CpuBackend::for_each(CpuBackend::kSerialBelow - 1, TeamSize{&small});
  CpuBackend::for_each(64 * CpuBackend::kSerialBelow, TeamSize{&large});
  EXPECT_EQ(small, 1);
  EXPECT_EQ(large, 2);
  EXPECT_EQ(CpuBackend::reduce(CpuBackend::kSerialBelow - 1, 0, TeamSizeOf{}, MaxInt{}), 1);
  EXPECT_EQ(CpuBackend::reduce(64 * CpuBackend::kSerialBelow, 0, TeamSizeOf{}, MaxInt{}), 2);
  omp_set_num_threads(saved);
}

TEST_P(NeighbourReach, MatchBruteForce3D) { random_cloud(3, false, false, 1, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForce2D) { random_cloud(2, false, false, 2, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicX3D) { random_cloud(3, true, false, 3, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicX2D) { random_cloud(2, true, false, 4, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicZ3D) { random_cloud(3, false, true, 5, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicXZ2D) { random_cloud(2, true, true, 6, GetParam()); }
TEST_P(NeighbourReach, TerrainShapedMatchBruteForce3D) { terrain_cloud(3, GetParam(), 7, false); }
TEST_P(NeighbourReach, TerrainShapedMatchBruteForce2D) { terrain_cloud(2, GetParam(), 8, false); }
TEST_P(NeighbourReach, TerrainShapedMatchBruteForcePeriodicX3D) { terrain_cloud(3, GetParam(), 9, true); }
INSTANTIATE_TEST_SUITE_P(CellsPerSupport, NeighbourReach, ::testing::Values(1, 2, 3));

// The column extents come from the particles whatever their order: reversed, shuffled and
// sorted orders give the same index.
TEST(CellIndex, ExtentsDoNotDependOnParticleOrder) {
  const double h = 0.05;
  GridView g = grid(3, 2, h, 10, 6, 30);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud c;
  for (int i = 0; i < 2000; ++i) c.add(g.ox + u(rng) * g.lx, g.oy + u(rng) * g.ly, g.oz + u(rng) * u(rng) * g.lz);
  auto cells_of = [&](std::vector<uint32_t> order) {
    Cloud o;
    for (uint32_t k : order) o.add(c.x[k], c.y[k], c.z[k]);
    const uint32_t n = uint32_t(o.size());
    std::vector<uint32_t> key(n), iz(n), perm(n);
    CpuBackend be;
    CellIndex<CpuBackend> index(g.ncols(), uint32_t(g.nz));
    CpuBackend::for_each(n, KeyPass{o.view(), g, key.data(), iz.data()});
    index.compact(be, n, key.data(), iz.data());
    std::vector<std::pair<uint32_t, uint32_t>> kc;  // (original particle, compact cell)
    for (uint32_t i = 0; i < n; ++i) kc.push_back({order[i], key[i]});
    std::sort(kc.begin(), kc.end());
    return std::make_pair(index.cells(), kc);
  };
  std::vector<uint32_t> order(c.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto a = cells_of(order);
  std::reverse(order.begin(), order.end());
  const auto b = cells_of(order);
  std::shuffle(order.begin(), order.end(), rng);
  const auto s = cells_of(order);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, s);
  EXPECT_GT(a.first, 0u);
}

// A grid of more than 2^32 cells in all (two columns 2^31 cells tall): runs that fit are indexed
// as on any grid, and runs that would wrap the 32-bit offsets stop the run with a message.
TEST(CellIndex, RunsPastTheThirtyTwoBitRangeStopWithAMessage) {
  const uint32_t nz = 1u << 31, ncols = 2;
  CpuBackend be;
  CellIndex<CpuBackend> index(ncols, nz);
  std::vector<uint32_t> key = {0, 0, 1, 1, ncols}, iz = {5, 9, 1u << 30, (1u << 30) + 2, 0};
  EXPECT_EQ(index.compact(be, 5, key.data(), iz.data()), 5u + 3u);
  EXPECT_EQ(key, (std::vector<uint32_t>{0, 4, 5, 7, 8}));  // the leaving particle gets the sentinel
  key = {0, 0, 1, 1};
  iz = {0, nz - 1, 0, nz - 1};
  try {
    index.compact(be, 4, key.data(), iz.data());
    FAIL() << "4,294,967,296 cells were indexed in 32 bits";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("4294967296 cells"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sekiryu::detail
