// Dams, buildings and boulders on the lattice: their columns and particle counts (generate()).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "generate_stages.h"
#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain::detail {

void place_structures(const Lattice& lat, const std::vector<Structure>& structures, const GenerateOptions& o, Model& m,
                      std::vector<int32_t>& st_n, std::vector<int16_t>& st_owner, std::vector<uint8_t>& roof_only) {
  const Dtm& dtm = lat.dtm;
  const double dp = lat.dp;
  const int64_t nxc = lat.nxc, nyc = lat.nyc;
  const std::vector<double>& zs = lat.zs;
  auto column = [&](int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) {
    return lat.column(gi, gj, x, y, who, what);
  };
  for (size_t si = 0; si < structures.size(); ++si) {
    const Structure& s = structures[si];
    StructureReport rep;
    rep.label = s.label();
    rep.height = s.height;
    std::vector<size_t> cols;
    const int16_t owner = int16_t(si + 1);
    if (s.type == Structure::Type::building) {
      rep.type = "building";
      columns_in(s.footprint, dp, [&](int64_t gi, int64_t gj, double x, double y) {
        const size_t c = column(gi, gj, x, y, rep.label, "building");
        if (st_owner[c]) return;
        st_owner[c] = owner;
        cols.push_back(c);
      });
      const int32_t n = std::max<int32_t>(1, int32_t(std::lround(s.height / dp)));
      for (size_t c : cols) {
        const int64_t i = int64_t(c) % nxc, j = int64_t(c) / nxc;
        bool wall = false;  // a column within `layers` of the outside (or of the lattice edge)
        for (int64_t b = j - o.layers; b <= j + o.layers && !wall; ++b)
          for (int64_t a = i - o.layers; a <= i + o.layers && !wall; ++a)
            wall = a < 0 || b < 0 || a >= nxc || b >= nyc || st_owner[size_t(b * nxc + a)] != owner;
        st_n[c] = n;
        roof_only[c] = !wall && n > o.layers;
        rep.particles += size_t(roof_only[c] ? o.layers : n);
        rep.top_z = std::max(rep.top_z, zs[c] + n * dp);
      }
    } else {
      rep.type = "check_dam";
      // A band at least dp / sqrt(2) either side of the axis is 4-connected on the lattice,
      // so flow cannot pass between its columns whatever the axis' direction.
      const double half = std::max(0.5 * s.thickness, dp * (0.5 * std::sqrt(2.0) + 1e-6));
      rep.effective_thickness = 2 * half;
      const Bounds2& b = s.axis.bounds;
      std::vector<size_t> band;
      for (int64_t gj = int64_t(std::floor((b.ymin - half) / dp)); gj <= int64_t(std::ceil((b.ymax + half) / dp)); ++gj)
        for (int64_t gi = int64_t(std::floor((b.xmin - half) / dp)); gi <= int64_t(std::ceil((b.xmax + half) / dp)); ++gi) {
          const double x = (double(gi) + 0.5) * dp, y = (double(gj) + 0.5) * dp;
          if (s.axis.distance(x, y) > half) continue;
          const size_t c = column(gi, gj, x, y, rep.label, "check dam");
          if (!st_owner[c]) band.push_back(c);
        }
      if (band.empty()) throw InputError(rep.label + ": covers no lattice column at dp = " + num(dp) + " m");
      // Height is measured on the axis (the thalweg where it crosses the channel), so on a
      // slope the dam's upstream face is lower and its downstream face taller, crest level.
      double ground = 1e300;
      for (const Ring& part : s.axis.parts)
        for (size_t k = 0; k + 1 < part.size(); ++k) {
          const double len = std::hypot(part[k + 1][0] - part[k][0], part[k + 1][1] - part[k][1]);
          const int n = std::max(1, int(std::ceil(len / (0.25 * dp))));
          for (int q = 0; q <= n; ++q) {
            const double t = double(q) / n;
            if (const auto z = dtm.elevation(part[k][0] + t * (part[k + 1][0] - part[k][0]),
                                             part[k][1] + t * (part[k + 1][1] - part[k][1])))
              ground = std::min(ground, *z);
          }
        }
      if (!(ground < 1e300)) throw InputError(rep.label + ": the DTM " + dtm.file + " has no ground along the dam's axis");
      rep.crest_z = s.crest_z ? *s.crest_z : ground + s.height;
      for (size_t c : band) {
        // To the nearest particle, as buildings: with floor a dam one particle high at a coarse
        // dp (2 m at dp 2 m) loses every column to rounding and the scene cannot be prepared.
        const int32_t n = int32_t(std::lround((rep.crest_z - zs[c]) / dp));
        if (n <= 0) continue;  // the bank stands above the crest (within dp/2) here
        st_owner[c] = owner;
        st_n[c] = n;
        cols.push_back(c);
        rep.particles += size_t(n);
        rep.top_z = std::max(rep.top_z, zs[c] + n * dp);
      }
      if (cols.empty())
        throw InputError(rep.label + ": the crest at z = " + num(rep.crest_z) + " m lies below the ground under the whole dam");
    }
    rep.columns = cols.size();
    m.structure += rep.particles;
    m.structures.push_back(rep);
  }
}

void place_boulders(const Lattice& lat, const std::vector<Boulder>& boulders, const std::vector<int16_t>& st_owner,
                    Model& m, std::vector<std::vector<BPoint>>& bpoints, std::vector<uint8_t>& boulder_col) {
  const Dtm& dtm = lat.dtm;
  const double dp = lat.dp;
  const int64_t i0 = lat.i0, j0 = lat.j0, nxc = lat.nxc, nyc = lat.nyc;
  const std::vector<double>& zs = lat.zs;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto column = [&](int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) {
    return lat.column(gi, gj, x, y, who, what);
  };
  {
    std::unordered_map<uint64_t, size_t> owner;  // (column, k) -> boulder
    for (size_t bi = 0; bi < boulders.size(); ++bi) {
      const Boulder& b = boulders[bi];
      TriMesh mesh = b.mesh;
      const V3 lo0 = mesh.lo(), hi0 = mesh.hi();
      double shift = 0;
      if (b.z) {
        shift = *b.z;
      } else {  // rest on the ground: the lowest vertex above the terrain under it by dp/2
        shift = -1e300;
        for (const V3& v : mesh.v) {
          const auto g = dtm.elevation(v[0], v[1]);
          if (!g) throw InputError(b.label + ": the DTM " + dtm.file + " has no ground under the boulder at " + at(v[0], v[1]));
          shift = std::max(shift, *g + 0.5 * dp - v[2]);
        }
      }
      for (V3& v : mesh.v) v[2] += shift;
      BoulderReport rep;
      rep.label = b.label;
      rep.mesh = b.mesh.file;
      rep.diameter = b.diameter;
      rep.mesh_volume = mesh.volume();
      rep.mass = b.density * rep.mesh_volume;
      const V3 g = mesh.centroid();
      rep.centre = {g[0], g[1], g[2]};
      const auto in = mesh.inertia();
      for (size_t k = 0; k < 9; ++k) rep.inertia[k] = b.density * in[k];
      const double zlo = lo0[2] + shift, zhi = hi0[2] + shift;
      for (int64_t gj = int64_t(std::floor(lo0[1] / dp)); gj <= int64_t(std::ceil(hi0[1] / dp)); ++gj)
        for (int64_t gi = int64_t(std::floor(lo0[0] / dp)); gi <= int64_t(std::ceil(hi0[0] / dp)); ++gi) {
          const double x = (double(gi) + 0.5) * dp, y = (double(gj) + 0.5) * dp;
          if (x < lo0[0] || x > hi0[0] || y < lo0[1] || y > hi0[1]) continue;
          std::optional<size_t> c;
          const int64_t i = gi - i0, j = gj - j0;
          const bool in_grid = i >= 0 && j >= 0 && i < nxc && j < nyc;
          const double zsurf = in_grid ? zs[size_t(j * nxc + i)] : nan;
          if (std::isnan(zsurf)) {  // outside the modelled terrain: an error if the boulder reaches here
            for (double z = zlo; z <= zhi; z += dp)
              if (mesh.contains({x, y, z})) column(gi, gj, x, y, rep.label, "boulder");
            continue;
          }
          const int32_t k0 = std::max<int32_t>(1, int32_t(std::ceil((zlo - zsurf) / dp)));
          const int32_t k1 = int32_t(std::floor((zhi - zsurf) / dp));
          for (int32_t k = k0; k <= k1; ++k) {
            if (!mesh.contains({x, y, zsurf + k * dp})) continue;
            if (!c) c = column(gi, gj, x, y, rep.label, "boulder");
            if (st_owner[*c])
              throw InputError(rep.label + ": the boulder overlaps " + m.structures[size_t(st_owner[*c] - 1)].label + " at " + at(x, y));
            const uint64_t key = (uint64_t(*c) << 20) ^ uint64_t(k);
            if (const auto [it, fresh] = owner.emplace(key, bi); !fresh)
              throw InputError(rep.label + ": the boulder overlaps " + boulders[it->second].label + " at " + at(x, y) + ", z = " +
                               num(zsurf + k * dp));
            bpoints[bi].push_back({*c, k});
            boulder_col[*c] = 1;
          }
        }
      if (bpoints[bi].empty())
        throw InputError(rep.label + ": the boulder (" + num(rep.mesh_volume) + " m3) holds no lattice point at dp = " + num(dp) + " m");
      rep.particles = bpoints[bi].size();
      rep.particle_volume = double(rep.particles) * dp * dp * dp;
      m.boulder += rep.particles;
      m.boulders.push_back(rep);
    }
  }
}

}  // namespace sekiryu::terrain::detail
