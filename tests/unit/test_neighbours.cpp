// Neighbour search (cell keys, counting sort, cell ranges, 3^d candidate cells) against brute
// force on random particles, many of them exactly on cell faces, with and without periodicity.
#include <gtest/gtest.h>

#include <random>
#include <algorithm>
#include <iterator>
#include <set>
#include <utility>

#include "engine/backend_cpu.h"
#include "engine/passes.h"

namespace sekiryu::detail {
namespace {

struct Cloud {
  std::vector<double> x, y, z;
  std::vector<Vec3f> vel;
  std::vector<float> rho;
  std::vector<uint32_t> id;
  std::vector<uint8_t> kind, group;
  ParticlesView view() {
    return {x.data(), y.data(), z.data(), vel.data(), rho.data(), id.data(), kind.data(), group.data(), nullptr, nullptr};
  }
};

void check(int dim, bool periodic_x, uint32_t seed, int reach) {
  const double h = 0.05, cell = 2 * h / reach;
  GridView g{};
  g.ox = -0.3; g.oy = dim == 3 ? -0.2 : -h; g.oz = 0.1;
  g.nx = 7 * reach; g.ny = dim == 3 ? 5 * reach : 1; g.nz = 6 * reach;
  g.reach = reach;
  g.cx = cell; g.cy = dim == 3 ? cell : 2 * h; g.cz = cell;
  g.lx = g.nx * g.cx; g.ly = g.ny * g.cy; g.lz = g.nz * g.cz;
  g.px = periodic_x;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const uint32_t n = 900;
  Cloud c;
  for (uint32_t i = 0; i < n; ++i) {
    double px = g.ox + u(rng) * g.lx, py = dim == 3 ? g.oy + u(rng) * g.ly : 0.0, pz = g.oz + u(rng) * g.lz;
    if (i % 3 == 0) px = g.ox + std::floor(u(rng) * g.nx) * cell;  // on a cell face
    if (i % 5 == 0) pz = g.oz + std::floor(u(rng) * g.nz) * cell;
    if (dim == 3 && i % 7 == 0) py = g.oy + std::floor(u(rng) * g.ny) * cell;
    c.x.push_back(px); c.y.push_back(py); c.z.push_back(pz);
    c.vel.push_back({0, 0, 0}); c.rho.push_back(1000); c.id.push_back(i); c.kind.push_back(0); c.group.push_back(0);
  }
  // Pairs exactly at the support radius: |r| = 2h is outside (W = 0 there).
  c.x[0] = g.ox + 3 * cell; c.x[1] = c.x[0] + 2 * h; c.y[1] = c.y[0]; c.z[1] = c.z[0];
  std::vector<uint32_t> key(n), perm(n);
  CpuBackend be;
  CpuBackend::for_each(n, KeyPass{c.view(), g, key.data()});
  be.sort(key.data(), perm.data(), n, g.ncells());
  Cloud s = c;
  for (uint32_t i = 0; i < n; ++i) {
    s.x[i] = c.x[perm[i]]; s.y[i] = c.y[perm[i]]; s.z[i] = c.z[perm[i]]; s.id[i] = c.id[perm[i]];
  }
  std::vector<uint32_t> cbegin(g.ncells() + 1);
  CpuBackend::for_each(g.ncells() + 1, CellBeginPass{key.data(), cbegin.data(), n});
  g.cbegin = cbegin.data();

  const float r2max = float(4 * h * h);
  std::set<std::pair<uint32_t, uint32_t>> found, brute;
  for (uint32_t i = 0; i < n; ++i) {
    int ix, iy, iz;
    cell_of(g, s.x[i], s.y[i], s.z[i], ix, iy, iz);
    auto f = [&](uint32_t j) {
      if (j == i) return;
      const Vec3f r = g.diff(s.x[i], s.y[i], s.z[i], s.x[j], s.y[j], s.z[j]);
      if (norm2(r) < r2max) {
        EXPECT_TRUE(found.insert({s.id[i], s.id[j]}).second) << "pair visited twice";
      }
    };
    for_each_candidate(g, ix, iy, iz, f);
  }
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double dx = c.x[i] - c.x[j];
      if (periodic_x) dx -= g.lx * std::floor(dx / g.lx + 0.5);
      const double dy = c.y[i] - c.y[j], dz = c.z[i] - c.z[j];
      if (float(dx * dx + dy * dy + dz * dz) < r2max) brute.insert({i, j});
    }
  EXPECT_GT(brute.size(), size_t(n));  // the test has substance
  std::vector<std::pair<uint32_t, uint32_t>> missing, extra;
  std::set_difference(brute.begin(), brute.end(), found.begin(), found.end(), std::back_inserter(missing));
  std::set_difference(found.begin(), found.end(), brute.begin(), brute.end(), std::back_inserter(extra));
  for (auto [i, j] : missing)
    ADD_FAILURE() << "missed pair " << i << "-" << j << " at (" << c.x[i] << ", " << c.y[i] << ", " << c.z[i] << ") and ("
                  << c.x[j] << ", " << c.y[j] << ", " << c.z[j] << ")";
  EXPECT_TRUE(extra.empty()) << extra.size() << " pairs found that are not neighbours";
}

class NeighbourReach : public ::testing::TestWithParam<int> {};
TEST_P(NeighbourReach, MatchBruteForce3D) { check(3, false, 1, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForce2D) { check(2, false, 2, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicX3D) { check(3, true, 3, GetParam()); }
TEST_P(NeighbourReach, MatchBruteForcePeriodicX2D) { check(2, true, 4, GetParam()); }
INSTANTIATE_TEST_SUITE_P(CellsPerSupport, NeighbourReach, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace sekiryu::detail
