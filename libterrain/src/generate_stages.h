#pragma once
// Private: the stages of generate() over one lattice. generate.cpp builds the lattice, the
// terrain boundary and the particles; generate_solids.cpp places dams, buildings and boulders;
// generate_volumes.cpp erosion beds and sources; generate_checks.cpp checks the inputs.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sekiryu/terrain/generate.h"

namespace sekiryu::terrain::detail {

std::string too_many(size_t n, const GenerateOptions& o, const std::string& what);
std::string at(double x, double y);
double target_volume(const Source& s);
std::string material_name(const GenerateOptions& o, int m);
double material_rho0(const GenerateOptions& o, int m);
void check_inputs(const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources, const GenerateOptions& o,
                  const std::vector<ErosionZone>& zones, const std::vector<Structure>& structures);

// Lattice columns whose centres lie inside a polygon, as (global i, global j, x, y).
template <class F>
void columns_in(const Polygon& poly, double dp, F&& f) {
  const int64_t gj0 = int64_t(std::floor(poly.bounds.ymin / dp)), gj1 = int64_t(std::ceil(poly.bounds.ymax / dp));
  for (int64_t gj = gj0; gj <= gj1; ++gj) {
    const double y = (double(gj) + 0.5) * dp;
    for (const auto& [xa, xb] : poly.spans(y))
      for (int64_t gi = int64_t(std::ceil(xa / dp - 0.5)); (double(gi) + 0.5) * dp < xb; ++gi)
        f(gi, gj, (double(gi) + 0.5) * dp, y);
  }
}

// The xy lattice of cell centres over the computation area: columns i in [0, nxc), j in
// [0, nyc), global index (i0 + i, j0 + j); zs the surface per column (NaN: outside the area or
// nodata).
struct Lattice {
  const Dtm& dtm;
  const Polygon* area;
  double dp;
  int64_t i0, j0, nxc, nyc;
  size_t ncols;
  const std::vector<double>& zs;
  // A polygon's column (global lattice index) inside the modelled terrain, or an error.
  size_t column(int64_t gi, int64_t gj, double x, double y, const std::string& who, const char* what) const;
};

// Structures: per column the particle count above the ground (st_n), the owner (1 + structure
// index) and whether only the roof is drawn; one report per structure in m.
void place_structures(const Lattice& lat, const std::vector<Structure>& structures, const GenerateOptions& o, Model& m,
                      std::vector<int32_t>& st_n, std::vector<int16_t>& st_owner, std::vector<uint8_t>& roof_only);

// Boulders: per boulder its lattice points (column, k: z = surface + k dp), and the columns any
// boulder holds.
struct BPoint { size_t c; int32_t k; };
void place_boulders(const Lattice& lat, const std::vector<Boulder>& boulders, const std::vector<int16_t>& st_owner,
                    Model& m, std::vector<std::vector<BPoint>>& bpoints, std::vector<uint8_t>& boulder_col);

// Erosion zones: bed particles per column (nbed) and their material.
void place_beds(const Lattice& lat, const std::vector<ErosionZone>& zones, const GenerateOptions& o,
                const std::vector<int32_t>& st_n, Model& m, std::vector<int32_t>& nbed, std::vector<uint8_t>& bed_mat);

// Source columns: (column, particle count, material); returns the number of source particles.
struct Col { size_t c; int32_t n; int material; };
size_t place_sources(const Lattice& lat, const std::vector<Source>& sources, const GenerateOptions& o,
                     const std::vector<int16_t>& st_owner, const std::vector<uint8_t>& boulder_col, Model& m,
                     std::vector<Col>& fluid_cols);

}  // namespace sekiryu::terrain::detail
