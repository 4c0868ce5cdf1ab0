#pragma once
// The compact cell index: cells are indexed per (ix, iy) column over the run of z cells between
// the column's lowest and highest occupied cell, so its memory follows the occupied cells (a
// terrain sheet is a few cells thick in every column) and not the domain's bounding box.
//
// Order: columns x-fastest then y, z cells contiguous inside a column. A neighbour query reads
// (2 reach + 1)^2 columns, each one contiguous range of particles, as the dense grid read rows.
//
// Per step: the key pass writes each particle's column (ncols: leaving) and z cell; `compact`
// finds each column's z extent (two atomics per column when the particles are still in last
// step's order), scans the extents into offsets and rewrites the keys as compact cell indices
// (the sentinel, one past the last cell, for leaving particles); the backend sorts by them;
// `build` finds every cell's first particle.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "sekiryu/sim/engine.h"  // SimulationError

#include "passes/neighbours.h"
#include "views.h"

namespace sekiryu::detail {

SK_HD void atomic_min_u32(uint32_t* a, uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMin(a, v);
#else
  uint32_t cur = __atomic_load_n(a, __ATOMIC_RELAXED);
  while (v < cur && !__atomic_compare_exchange_n(a, &cur, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
  }
#endif
}
SK_HD void atomic_max_u32(uint32_t* a, uint32_t v) {
#if defined(__CUDA_ARCH__)
  atomicMax(a, v);
#else
  uint32_t cur = __atomic_load_n(a, __ATOMIC_RELAXED);
  while (v > cur && !__atomic_compare_exchange_n(a, &cur, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
  }
#endif
}

struct ColumnResetPass {
  uint32_t* zlo;
  uint32_t* top;
  uint32_t ncols;
  SK_HD void operator()(uint32_t c) const {
    if (c < ncols) zlo[c] = 0xffffffffu;
    top[c] = 0;
  }
};

// Each column's lowest z cell (zlo) and highest plus one (top). Only a particle whose
// predecessor is in another column or higher can hold its column's minimum first in array
// order (and the mirror for the maximum), so sorted particles cost two atomics per column.
struct ColumnExtentPass {
  const uint32_t* col;
  const uint32_t* iz;
  uint32_t* zlo;
  uint32_t* top;
  uint32_t n, ncols;
  SK_HD void operator()(uint32_t i) const {
    const uint32_t c = col[i];
    if (c >= ncols) return;
    const uint32_t z = iz[i];
    if (i == 0 || col[i - 1] != c || iz[i - 1] > z) atomic_min_u32(zlo + c, z);
    if (i + 1 == n || col[i + 1] != c || iz[i + 1] < z) atomic_max_u32(top + c, z + 1);
  }
};

// top -> cells per column, in place; element ncols (past the columns) is 0, so the exclusive
// scan's last element is the number of cells.
struct ColumnCountPass {
  const uint32_t* zlo;
  uint32_t* cnt;
  uint32_t ncols;
  SK_HD void operator()(uint32_t c) const { cnt[c] = (c < ncols && cnt[c] > 0) ? cnt[c] - zlo[c] : 0u; }
};

struct CompactKeyPass {
  uint32_t* key;  // in: column (ncols: leaving); out: compact cell (the sentinel off[ncols]: leaving)
  const uint32_t* iz;
  const uint32_t* zlo;
  const uint32_t* off;
  uint32_t ncols;
  SK_HD void operator()(uint32_t i) const {
    const uint32_t c = key[i];
    key[i] = c < ncols ? off[c] + (iz[i] - zlo[c]) : off[ncols];
  }
};

// cbegin[k] = first i with key[i] >= k, for k in [0, ncells]: a binary search per cell, so the
// work is even across threads however the particles fall into cells.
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

struct CountOf {
  const uint32_t* cnt;
  SK_HD uint64_t operator()(uint32_t c) const { return cnt[c]; }
};
struct Sum64 {
  SK_HD uint64_t operator()(uint64_t a, uint64_t b) const { return a + b; }
};

// Activity, in two passes: the cells that hold a fluid particle (deposited fluid counts too: a
// superset of the neighbours the passes use, so no particle that would sum a term skips its
// sweep), then each such cell marks every held cell within reach (races write the same 1), from
// its first particle's position: once per cell, not per particle.
struct FluidCellPass {
  const uint8_t* kind;
  const uint32_t* key;
  uint8_t* fluid;
  SK_HD void operator()(uint32_t i) const {
    if (kind[i] == uint8_t(Kind::fluid)) fluid[key[i]] = 1;
  }
};
struct NearFluidPass {
  ParticlesView p;
  GridView g;
  const uint8_t* fluid;
  uint8_t* near;
  SK_HD void operator()(uint32_t k) const {
    if (!fluid[k]) return;
    const uint32_t j = g.cbegin[k];
    int ix, iy, iz;
    cell_of(g, p.x[j], p.y[j], p.z[j], ix, iy, iz);
    auto mark = [&](uint32_t ka, uint32_t kb) SK_INLINE_LAMBDA {
      for (uint32_t c = ka; c <= kb; ++c) near[c] = 1;
    };
    for_each_cell_run(g, ix, iy, iz, mark);
  }
};

// Particles that sweep their neighbours this step: all but the sleeping fixed boundary.
struct AwakeOf {
  GridView g;
  const uint8_t* kind;
  SK_HD uint32_t operator()(uint32_t i) const { return asleep(g, kind[i], i) ? 0u : 1u; }
};
struct SumU32 {
  SK_HD uint32_t operator()(uint32_t a, uint32_t b) const { return a + b; }
};

template <class B>
class CellIndex {
  template <class T> using Buf = typename B::template Buffer<T>;

 public:
  explicit CellIndex(uint32_t ncols = 0, uint32_t nz = 1) { set_columns(ncols, nz); }

  void set_columns(uint32_t ncols, uint32_t nz) {
    ncols_ = ncols;
    fits_32_ = double(ncols) * double(nz) < double(std::numeric_limits<uint32_t>::max());
    zlo_.resize(ncols);
    off_.resize(size_t(ncols) + 1);
  }

  // key: column per particle (ncols: leaving); iz: z cell. Rewrites key as compact cells and
  // returns the number of cells, which is also the key of every leaving particle.
  uint32_t compact(B& be, uint32_t n, uint32_t* key, const uint32_t* iz) {
    // off_ holds each column's top, then its cell count, then (scanned in place) its offset.
    B::for_each(ncols_ + 1, ColumnResetPass{zlo_.data(), off_.data(), ncols_});
    B::for_each(n, ColumnExtentPass{key, iz, zlo_.data(), off_.data(), n, ncols_});
    B::for_each(ncols_ + 1, ColumnCountPass{zlo_.data(), off_.data(), ncols_});
    // 32-bit offsets would wrap silently past 4.29e9 cells: only a grid with that many cells in
    // all can get there, and only such a grid pays for the wide sum first.
    if (!fits_32_) {
      const uint64_t total = be.reduce(ncols_, uint64_t(0), CountOf{off_.data()}, Sum64{});
      if (total >= std::numeric_limits<uint32_t>::max())
        throw SimulationError("the cell index needs " + std::to_string(total) +
                              " cells (over 4.29e9): particles spread over too tall a range of the grid's columns");
    }
    be.exclusive_scan(off_.data(), ncols_ + 1);
    B::for_each(n, CompactKeyPass{key, iz, zlo_.data(), off_.data(), ncols_});
    ncells_ = B::read(off_.data() + ncols_);
    return ncells_;
  }

  // key: sorted compact cells. The cell table grows by an eighth past the need so that a flow
  // spreading over new cells does not reallocate every step.
  void build(const uint32_t* key, uint32_t n) {
    if (cbegin_.size() < size_t(ncells_) + 1) cbegin_.resize(size_t(ncells_) + 1 + ncells_ / 8);
    B::for_each(ncells_ + 1, CellBeginPass{key, cbegin_.data(), n});
  }

  // Activity: which held cells are within reach of a fluid particle (g: this step's index, the
  // particles sorted by it).
  void mark_near(const ParticlesView& p, const GridView& g, const uint32_t* key, uint32_t n) {
    if (near_.size() < cbegin_.size()) {
      near_.resize(cbegin_.size());
      fluid_.resize(cbegin_.size());
    }
    B::for_each(ncells_, FillPass<uint8_t>{near_.data(), uint8_t(0)});
    B::for_each(ncells_, FillPass<uint8_t>{fluid_.data(), uint8_t(0)});
    B::for_each(n, FluidCellPass{p.kind, key, fluid_.data()});
    B::for_each(ncells_, NearFluidPass{p, g, fluid_.data(), near_.data()});
  }
  const uint8_t* near() const { return near_.empty() ? nullptr : near_.data(); }
  // Particles that swept their neighbours in the last step (g with this index's near attached).
  size_t awake(const GridView& g, const uint8_t* kind, uint32_t n, B& be) const {
    return be.reduce(n, 0u, AwakeOf{g, kind}, SumU32{});
  }

  uint32_t cells() const { return ncells_; }
  // The first particle of the leaving ones (the sentinel's cell): valid after build.
  uint32_t end_of_cells() const { return B::read(cbegin_.data() + ncells_); }
  void attach(GridView& g) const {
    g.zlo = zlo_.data();
    g.off = off_.data();
    g.cbegin = cbegin_.data();
  }
  size_t bytes() const { return zlo_.bytes() + off_.bytes() + cbegin_.bytes() + near_.bytes() + fluid_.bytes(); }

 private:
  uint32_t ncols_ = 0, ncells_ = 0;
  bool fits_32_ = true;  // the whole grid has fewer than 2^32 - 1 cells: no run of columns can overflow
  Buf<uint32_t> zlo_, off_, cbegin_;
  Buf<uint8_t> near_, fluid_;  // activity only: cells near a fluid particle, cells holding one
};

}  // namespace sekiryu::detail
