#pragma once
// Column keys, the sort's gathers and the cell of a position.
#include "../views.h"

namespace sekiryu::detail {

// Column key per particle (ix + nx iy) and its z cell, for the cell index (cell_index.h).
// Key ncols: outside the domain, not finite, or (terrain outflow, `floor` set) a fluid particle
// over a column without terrain or more than `below` under its lowest fixed boundary particle
// (NaN floor: no terrain there). They sort last; the engine removes or reports them.
struct KeyPass {
  ParticlesView p;
  GridView g;
  uint32_t* key;
  uint32_t* iz;
  const float* floor = nullptr;  // per column, terrain outflow only
  float below = 0;
  SK_HD void operator()(uint32_t i) const {
    const double x = p.x[i], y = p.y[i], z = p.z[i];
    const Vec3f v = p.vel[i];
    const float r = p.rho[i];
    const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(v.x) &&
                        std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(r);
    const int cx = finite ? GridView::axis_cell(x, g.ox, g.cx, g.nx) : -1;
    const int cy = finite ? GridView::axis_cell(y, g.oy, g.cy, g.ny) : -1;
    const int cz = finite ? GridView::axis_cell(z, g.oz, g.cz, g.nz) : -1;
    bool inside = cx >= 0 && cx < g.nx && cy >= 0 && cy < g.ny && cz >= 0 && cz < g.nz;
    if (inside && floor && p.kind[i] == uint8_t(Kind::fluid))
      inside = z >= double(floor[g.column(cx, cy)]) - double(below);  // false on NaN
    key[i] = inside ? g.column(cx, cy) : g.ncols();
    iz[i] = inside ? uint32_t(cz) : 0u;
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
