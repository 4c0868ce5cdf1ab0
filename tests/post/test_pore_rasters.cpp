// Basal pore pressure and liquefaction ratio rasters (issue 36; CellState::pore_pressure and
// ::liquefaction, products max-pore-pressure and max-liquefaction): the 0.5 m slab of synthetic.h
// at rest with hydrostatic densities (c0 = 20 m/s), its particles carrying a transported pore
// pressure of half the hydrostatic pressure, p_w = 0.5 rho g (surface - z). Over the bottom layer
// (the particles at z = dp/2) the basal pore pressure is 0.5 rho g (d - dp/2) = 2329.9 Pa and the
// ratio p_w / p 0.5; a snapshot without the field gives no rasters and no products.
#include <gtest/gtest.h>

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "post/band.h"
#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

constexpr double kC0 = 20, kG = 9.81, kRho = 1000;

// The settled slab; with `ratio` > 0 every fluid particle carries p_w = ratio rho g (surface - z)
// (boundaries 0), with `ratio_above` for the particles above the bottom layer (z >= dp).
ParticleSet pore_slab(const Plane& pl, double ratio, double ratio_above = -1) {
  ParticleSet p = pl.make();
  make_hydrostatic(p, [&](double, double) { return pl.thick; }, kC0);
  if (ratio <= 0) return p;
  p.pore_pressure.assign(p.size(), 0.0f);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid)) continue;
    const double r = (ratio_above >= 0 && p.pos[i].z >= pl.dp) ? ratio_above : ratio;
    p.pore_pressure[i] = float(r * kRho * kG * (pl.thick - p.pos[i].z));
  }
  return p;
}

// {cells, mean, max |v - expect|} over the cells whose centre lies inside the footprint.
struct Over {
  int cells = 0;
  double mean = 0, worst = 0;
};
Over over_footprint(const Raster& r, const Plane& pl, double expect) {
  Over o;
  const auto& gt = r.grid.geotransform;
  for (int row = 0; row < r.grid.ny; ++row)
    for (int c = 0; c < r.grid.nx; ++c) {
      const double x = gt[0] + (c + 0.5) * gt[1], y = gt[3] + (row + 0.5) * gt[5];
      if (x < pl.fx0 || x > pl.fx1 || y < pl.fy0 || y > pl.fy1) continue;
      const double v = r.v[size_t(row) * size_t(r.grid.nx) + size_t(c)];
      o.mean += v;
      o.worst = std::max(o.worst, std::abs(v - expect));
      ++o.cells;
    }
  if (o.cells) o.mean /= o.cells;
  return o;
}

TEST(PoreRasters, UniformLayerReadsItsPorePressureAndHalfLiquefaction) {
  const Plane pl;
  GaugeEos eos(kC0);
  const ParticleSet p = pore_slab(pl, 0.5);
  const Grid grid = make_grid(p, pl.dp, 0, nullptr, "");
  const CellState s = bin_particles(p, meta_for(pl.dp, 0), grid, DepthMethod::column, &eos);
  ASSERT_EQ(s.pore_pressure.v.size(), grid.size());
  ASSERT_EQ(s.liquefaction.v.size(), grid.size());
  // The bottom layer is the particles at z = dp/2: p_w = 0.5 rho g (d - dp/2), not extrapolated.
  const double pw = 0.5 * kRho * kG * (pl.thick - pl.dp / 2);
  const Over a = over_footprint(s.pore_pressure, pl, pw), b = over_footprint(s.liquefaction, pl, 0.5);
  const Over tot = over_footprint(s.pressure, pl, kRho * kG * pl.thick);
  std::printf("  pore rasters, 0.5 m slab, p_w = p/2: %d cells, basal p_w mean %.3f Pa (expected %.3f, worst "
              "|error| %.4f Pa), p_w/p mean %.6f (worst |error| %.2e); basal p %.2f Pa\n",
              a.cells, a.mean, pw, a.worst, b.mean, b.worst, tot.mean);
  ASSERT_EQ(a.cells, 800);
  ASSERT_EQ(b.cells, 800);
  EXPECT_LT(a.worst, 1e-4 * pw);  // 0.23 Pa
  EXPECT_LT(b.worst, 1e-4);
  // Dry terrain reads 0 in both (cell 0 is the grid's corner, far from the slab).
  EXPECT_EQ(s.pore_pressure.v[0], 0.0f);
  EXPECT_EQ(s.liquefaction.v[0], 0.0f);

  // Only the bottom layer counts: the layers above carrying p_w = p change neither raster.
  const ParticleSet q = pore_slab(pl, 0.5, 1.0);
  const CellState t = bin_particles(q, meta_for(pl.dp, 0), grid, DepthMethod::column, &eos);
  EXPECT_EQ(t.pore_pressure.v, s.pore_pressure.v);
  EXPECT_EQ(t.liquefaction.v, s.liquefaction.v);
  // ... and a bottom layer at p_w = p reads 1.
  const CellState u = bin_particles(pore_slab(pl, 1.0, 0.5), meta_for(pl.dp, 0), grid, DepthMethod::column, &eos);
  EXPECT_LT(over_footprint(u.liquefaction, pl, 1.0).worst, 1e-4);

  // Without the field, or without an EOS: no pore rasters (the basal pressure is still made).
  const CellState none = bin_particles(pore_slab(pl, 0), meta_for(pl.dp, 0), grid, DepthMethod::column, &eos);
  EXPECT_TRUE(none.pore_pressure.v.empty());
  EXPECT_TRUE(none.liquefaction.v.empty());
  EXPECT_EQ(none.pressure.v, s.pressure.v);
  const CellState no_eos = bin_particles(p, meta_for(pl.dp, 0), grid, DepthMethod::column);
  EXPECT_TRUE(no_eos.pore_pressure.v.empty());
  EXPECT_TRUE(no_eos.liquefaction.v.empty());
  // A field that is not one value per particle is an input error.
  ParticleSet bad = p;
  bad.pore_pressure.pop_back();
  EXPECT_THROW(bin_particles(bad, meta_for(pl.dp, 0), grid, DepthMethod::column, &eos), InputError);
}

// One of a raster file's metadata items.
std::string tag_of(const fs::path& file, const char* key) {
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_RASTER, nullptr, nullptr, nullptr)));
  const char* v = ds ? ds->GetMetadataItem(key) : nullptr;
  return v ? v : "";
}
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> v;
  if (!fs::exists(dir)) return v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}
std::string bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Three snapshots: dry, the slab at p_w = p/2, the slab at p_w = 0.3 p (the maxima keep the
// second). The same run without the field: the products are absent and max_pressure.tif is the same.
TEST(PoreRasters, ExportWritesTheMaximaOnlyForRunsCarryingTheField) {
  GDALAllRegister();
  TempDir tmp("pore_rasters");
  const Plane pl;
  auto write_run = [&](const fs::path& run, bool pore) {
    fs::create_directories(run / "snapshots");
    ParticleSet dry = pl.make(false);
    if (pore) dry.pore_pressure.assign(dry.size(), 0.0f);
    write_snapshot((run / "snapshots/snap_0000.h5").string(), dry, meta_for(pl.dp, 0));
    write_snapshot((run / "snapshots/snap_0001.h5").string(), pore_slab(pl, pore ? 0.5 : 0), meta_for(pl.dp, 1));
    write_snapshot((run / "snapshots/snap_0002.h5").string(), pore_slab(pl, pore ? 0.3 : 0), meta_for(pl.dp, 2));
  };
  write_run(tmp.path / "wet", true);
  write_run(tmp.path / "plain", false);
  ExportOptions o;
  const GaugeEos eos(kC0);
  o.eos = eos;  // a named copy: moving a temporary into the optional trips g++ 12's -Wmaybe-uninitialized under ASan
  o.what = {"max-pressure,max-pore-pressure,max-liquefaction"};
  o.out_dir = (tmp.path / "wet_out").string();
  export_run((tmp.path / "wet").string(), o);
  const fs::path out = tmp.path / "wet_out";
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"max_liquefaction.tif", "max_pore_pressure.tif", "max_pressure.tif"}));
  const double xc = 1.51, yc = 1.01, pw = 0.5 * kRho * kG * (pl.thick - pl.dp / 2);
  const float got_pw = value_at(out / "max_pore_pressure.tif", xc, yc), got_r = value_at(out / "max_liquefaction.tif", xc, yc);
  std::printf("  export: max basal p_w %.3f Pa (expected %.3f), max p_w/p %.6f\n", got_pw, pw, got_r);
  EXPECT_NEAR(got_pw, pw, 1e-4 * pw);
  EXPECT_NEAR(got_r, 0.5, 1e-4);
  EXPECT_EQ(value_at(out / "max_pore_pressure.tif", 0.1, yc), 0.0f);  // dry terrain
  EXPECT_EQ(value_at(out / "max_liquefaction.tif", 0.1, yc), 0.0f);
  EXPECT_EQ(tag_of(out / "max_pore_pressure.tif", "SEKIRYU_PRODUCT"), "max-pore-pressure");
  EXPECT_EQ(tag_of(out / "max_pore_pressure.tif", "SEKIRYU_UNIT"), "Pa");
  EXPECT_EQ(tag_of(out / "max_liquefaction.tif", "SEKIRYU_PRODUCT"), "max-liquefaction");
  EXPECT_EQ(tag_of(out / "max_liquefaction.tif", "SEKIRYU_UNIT"), "1");
  EXPECT_NE(tag_of(out / "max_liquefaction.tif", "SEKIRYU_METHOD").find("p_w"), std::string::npos);
  EXPECT_EQ(tag_of(out / "max_pressure.tif", "SEKIRYU_UNIT"), "");  // the existing rasters keep their tags

  // The run without the field: max-pressure alone, byte for byte the same, and no warning.
  o.what = {"max-pressure"};
  o.out_dir = (tmp.path / "plain_out").string();
  export_run((tmp.path / "plain").string(), o);
  EXPECT_EQ(bytes_of(tmp.path / "plain_out/max_pressure.tif"), bytes_of(out / "max_pressure.tif"));
  // The default set leaves the pore products out silently for it and writes them for the other.
  o.what = {};
  o.out_dir = (tmp.path / "plain_all").string();
  const ExportResult plain = export_run((tmp.path / "plain").string(), o);
  for (const auto& w : plain.warnings) EXPECT_EQ(w.find("pore"), std::string::npos) << w;
  EXPECT_TRUE(fs::exists(tmp.path / "plain_all/max_pressure.tif"));
  EXPECT_FALSE(fs::exists(tmp.path / "plain_all/max_pore_pressure.tif"));
  EXPECT_FALSE(fs::exists(tmp.path / "plain_all/max_liquefaction.tif"));
  o.out_dir = (tmp.path / "wet_all").string();
  export_run((tmp.path / "wet").string(), o);
  EXPECT_TRUE(fs::exists(tmp.path / "wet_all/max_pore_pressure.tif"));
  EXPECT_TRUE(fs::exists(tmp.path / "wet_all/max_liquefaction.tif"));
  // Asked for by name on a run without the field: an error naming it, nothing written.
  o.what = {"deposit, max-liquefaction"};
  o.out_dir = (tmp.path / "plain_named").string();
  std::string msg;
  try {
    export_run((tmp.path / "plain").string(), o);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("max-liquefaction"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pore_pressure"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(tmp.path / "plain_named"));
}

}  // namespace
}  // namespace sekiryu::post
