#pragma once
// Cell keys, cell ranges, the sort's gathers and the cell of a position.
#include "../views.h"

namespace sekiryu::detail {

// Cell key per particle; particles outside the domain or with non-finite state get key
// ncells, which sorts last, so one read after the sort tells whether the run must stop.
// Key ncells: outside the domain, not finite, or (terrain outflow, `floor` set) a fluid particle
// over a column without terrain or more than `below` under its lowest fixed boundary particle
// (NaN floor: no terrain there). They sort last; the engine removes or reports them.
struct KeyPass {
  ParticlesView p;
  GridView g;
  uint32_t* key;
  const float* floor = nullptr;  // per (ix, iy) column, terrain outflow only
  float below = 0;
  SK_HD void operator()(uint32_t i) const {
    const double x = p.x[i], y = p.y[i], z = p.z[i];
    const Vec3f v = p.vel[i];
    const float r = p.rho[i];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(v.x) &&
                        std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(r);
    const int ix = finite ? GridView::axis_cell(x, g.ox, g.cx, g.nx) : -1;
    const int iy = finite ? GridView::axis_cell(y, g.oy, g.cy, g.ny) : -1;
    const int iz = finite ? GridView::axis_cell(z, g.oz, g.cz, g.nz) : -1;
    bool inside = ix >= 0 && ix < g.nx && iy >= 0 && iy < g.ny && iz >= 0 && iz < g.nz;
    if (inside && floor && p.kind[i] == uint8_t(Kind::fluid))
      inside = z >= double(floor[size_t(iy) * size_t(g.nx) + size_t(ix)]) - double(below);  // false on NaN
    key[i] = inside ? g.key(ix, iy, iz) : g.ncells();
  }
};

// cbegin[k] = first i with key[i] >= k, for k in [0, ncells]: a binary search per cell, so the
// work is even across threads however sparse the grid is.
struct CellBeginPass {
  const uint32_t* key;
  uint32_t* cbegin;
  uint32_t n;
  SK_HD void operator()(uint32_t k) const {
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2;
      if (key[mid] < k) lo = mid + 1; else hi = mid;
    }
    cbegin[k] = lo;
  }
};

template <class T>
struct GatherPass {
  T* dst;
  const T* src;
  const uint32_t* perm;
  SK_HD void operator()(uint32_t i) const { dst[i] = src[perm[i]]; }
};

// A Sym3 field reordered in two 12-byte halves through the 12-byte scratch: gather half k into
// the scratch, then put it back in place.
struct GatherSym3HalfPass {
  float* dst;        // scratch, 3 floats per particle
  const float* src;  // the Sym3 field as 6 floats per particle
  const uint32_t* perm;
  int half;
  SK_HD void operator()(uint32_t i) const {
    const float* s = src + 6 * size_t(perm[i]) + 3 * half;
    dst[3 * size_t(i)] = s[0]; dst[3 * size_t(i) + 1] = s[1]; dst[3 * size_t(i) + 2] = s[2];
  }
};
struct PutSym3HalfPass {
  float* field;
  const float* src;
  int half;
  SK_HD void operator()(uint32_t i) const {
    float* d = field + 6 * size_t(i) + 3 * half;
    d[0] = src[3 * size_t(i)]; d[1] = src[3 * size_t(i) + 1]; d[2] = src[3 * size_t(i) + 2];
  }
};

SK_HD void cell_of(const GridView& g, double x, double y, double z, int& ix, int& iy, int& iz) {
  ix = GridView::axis_cell(x, g.ox, g.cx, g.nx);
  iy = GridView::axis_cell(y, g.oy, g.cy, g.ny);
  iz = GridView::axis_cell(z, g.oz, g.cz, g.nz);
  ix = ix >= g.nx ? g.nx - 1 : ix;
  iy = iy >= g.ny ? g.ny - 1 : iy;
  iz = iz >= g.nz ? g.nz - 1 : iz;
}

template <class T>
struct FillPass {
  T* a;
  T v;
  SK_HD void operator()(uint32_t i) const { a[i] = v; }
};

}  // namespace sekiryu::detail
