// Hazard products from synthetic snapshots: a 0.5 m slab on a plane and on a 30-degree slope
// (boundary particles in 2 layers under the terrain surface, fluid on the dp lattice above it).
// Depth within 5% in the interior, extent area within 2%, files that GDAL opens with the
// given CRS and geotransform, and clear errors with nothing written for bad inputs.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "sekiryu/post/export.h"
#include "sekiryu/sim/snapshot_io.h"
#include "post/band.h"
#include "post/synthetic.h"

namespace sekiryu::post {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// Terrain z = x tan(30 deg) for x in [0, lx]; a slab 0.5 m thick normal to it, clipped to
// x in [fx0, fx1) and y in [fy0, fy1): vertical thickness 0.5 / cos(30 deg).
struct Slope {
  double dp = 0.025, lx = 3, ly = 1, fx0 = 0.5, fx1 = 2.5, fy0 = 0.25, fy1 = 0.75, thick = 0.5;
  double theta = 30 * kPi / 180;
  ParticleSet make() const {
    ParticleSet p;
    const double c = std::cos(theta), s = std::sin(theta);
    const int ns = int(lx / c / dp) + 1, ny = int(std::lround(ly / dp)), nn = int(std::lround(thick / dp));
    for (int j = 0; j < ny; ++j) {
      const double y = (j + 0.5) * dp;
      for (int i = 0; i < ns; ++i) {
        const double a = i * dp;  // along the slope
        for (int k = 0; k < 2; ++k) {
          const double n = -(k + 0.5) * dp;
          add(p, {a * c - n * s, y, a * s + n * c}, Kind::boundary_fixed);
        }
      }
      if (y < fy0 || y >= fy1) continue;
      for (int i = -nn; i < ns + nn; ++i)
        for (int k = 0; k < nn; ++k) {
          const double a = i * dp, n = (k + 0.5) * dp, x = a * c - n * s;
          if (x >= fx0 && x < fx1) add(p, {x, y, a * s + n * c}, Kind::fluid);
        }
    }
    return p;
  }
  double vertical() const { return thick / std::cos(theta); }
  double footprint() const { return (fx1 - fx0) * (fy1 - fy0); }
};

struct Stats {
  double mean = 0, max = 0;  // relative errors
  int cells = 0;
};

// Relative depth error over cells whose centre is at least `margin` inside the fluid box.
Stats interior_error(const Raster& d, double x0, double x1, double y0, double y1, double margin, double expect) {
  Stats s;
  const auto& gt = d.grid.geotransform;
  for (int r = 0; r < d.grid.ny; ++r)
    for (int c = 0; c < d.grid.nx; ++c) {
      const double x = gt[0] + (c + 0.5) * gt[1], y = gt[3] + (r + 0.5) * gt[5];
      if (x < x0 + margin || x > x1 - margin || y < y0 + margin || y > y1 - margin) continue;
      const float v = d.v[size_t(r) * d.grid.nx + c];
      const double e = v == kNodata ? 1.0 : std::abs(v - expect) / expect;
      s.mean += e;
      s.max = std::max(s.max, e);
      ++s.cells;
    }
  if (s.cells) s.mean /= s.cells;
  return s;
}

class DepthMethods : public ::testing::TestWithParam<DepthMethod> {};

TEST_P(DepthMethods, SlabOnPlane) {
  const Plane pl;
  const ParticleSet p = pl.make();
  const SnapshotMeta m = meta_for(pl.dp, 0);
  const Grid g = make_grid(p, pl.dp, 0, nullptr, "");
  EXPECT_EQ(g.nx, 60);
  EXPECT_EQ(g.ny, 40);
  const CellState s = bin_particles(p, m, g, GetParam());
  const Stats e = interior_error(s.depth, pl.fx0, pl.fx1, pl.fy0, pl.fy1, 2 * pl.dp, 0.5);
  std::printf("plane, %s: %d interior cells, depth error mean %.3f%% max %.3f%%\n",
              GetParam() == DepthMethod::column ? "column" : "surface", e.cells, 100 * e.mean, 100 * e.max);
  ASSERT_GT(e.cells, 500);
  EXPECT_LT(e.max, 0.05);
  // Terrain at z = 0 everywhere; dry terrain has depth 0, speed 0.
  for (size_t c = 0; c < g.size(); ++c) EXPECT_NEAR(s.terrain.v[c], 0.0, 1e-9);
  EXPECT_EQ(s.depth.v[0], 0.0f);
}

TEST_P(DepthMethods, SlabOnThirtyDegreeSlope) {
  const Slope sl;
  const ParticleSet p = sl.make();
  const SnapshotMeta m = meta_for(sl.dp, 0);
  const std::array<double, 6> gt{0, sl.dp, 0, sl.ly, 0, -sl.dp};
  const Grid g = make_grid(p, sl.dp, 0, &gt, "");
  EXPECT_EQ(g.geotransform, gt);
  const CellState s = bin_particles(p, m, g, GetParam());
  const Stats e = interior_error(s.depth, sl.fx0, sl.fx1, sl.fy0, sl.fy1, 2 * sl.dp, sl.vertical());
  std::printf("30-degree slope, %s: %d interior cells, depth error mean %.3f%% max %.3f%% (expected %.4f m)\n",
              GetParam() == DepthMethod::column ? "column" : "surface", e.cells, 100 * e.mean, 100 * e.max,
              sl.vertical());
  ASSERT_GT(e.cells, 500);
  EXPECT_LT(e.max, 0.05);
  EXPECT_LT(e.mean, 0.02);
}

// Why column is the default: a disordered slab (positions jittered by up to +-0.6 dp, as
// after flow) with 1% of its particles thrown 1 m up as spray. The column count keeps the
// volume; the highest particle follows the spray.
TEST_P(DepthMethods, DisorderedSlabWithSpray) {
  const Plane pl;
  ParticleSet p = pl.make();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  int fluid = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid)) continue;
    p.pos[i].x += u(rng) * pl.dp;
    p.pos[i].y += u(rng) * pl.dp;
    p.pos[i].z = std::max(0.5 * pl.dp, p.pos[i].z + u(rng) * pl.dp);
    if (++fluid % 100 == 0) p.pos[i].z += 1.0;
  }
  const SnapshotMeta m = meta_for(pl.dp, 0);
  for (const double cell : {pl.dp, 2 * pl.dp}) {
    const Grid g = make_grid(p, pl.dp, cell, nullptr, "");
    const CellState s = bin_particles(p, m, g, GetParam());
    const Stats e = interior_error(s.depth, pl.fx0, pl.fx1, pl.fy0, pl.fy1, 2 * cell, 0.5);
    std::printf("disordered plane + 1%% spray, %s, cell %.2f m: depth error mean %.2f%% max %.2f%%\n",
                GetParam() == DepthMethod::column ? "column" : "surface", cell, 100 * e.mean, 100 * e.max);
    if (GetParam() == DepthMethod::column && cell > pl.dp) {
      EXPECT_LT(e.mean, 0.05);
    }
    if (GetParam() == DepthMethod::surface) {
      EXPECT_GT(e.max, 1.0);  // the spray sets the surface
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Post, DepthMethods, ::testing::Values(DepthMethod::column, DepthMethod::surface),
                         [](const auto& param_info) { return param_info.param == DepthMethod::column ? "column" : "surface"; });

// Basal pressure (max-pressure): a fluid at rest with hydrostatic densities (inverse Tait of
// p = rho g (surface - z)) reads rho g d at the bed, d the vertical depth, in every flowing cell.
TEST(BasalPressure, HydrostaticSlabOnPlaneAndSlope) {
  const double c0 = 20, g = 9.81;
  GaugeEos eos;
  eos.c0 = c0;
  {
    const Plane pl;
    ParticleSet p = pl.make();
    make_hydrostatic(p, [&](double, double) { return pl.thick; }, c0);
    const Grid grid = make_grid(p, pl.dp, 0, nullptr, "");
    const CellState s = bin_particles(p, meta_for(pl.dp, 0), grid, DepthMethod::column, &eos);
    ASSERT_EQ(s.pressure.v.size(), grid.size());
    const double exact = 1000 * g * pl.thick;
    // Every cell of the footprint (the bottom layer needs no neighbours), and 0 on dry terrain.
    const Stats e = interior_error(s.pressure, pl.fx0, pl.fx1, pl.fy0, pl.fy1, 0.25 * pl.dp, exact);
    std::printf("basal pressure, 0.5 m slab on a plane: %d cells, error mean %.4f%% max %.4f%% (rho g d = %.1f Pa)\n",
                e.cells, 100 * e.mean, 100 * e.max, exact);
    ASSERT_EQ(e.cells, 800);
    EXPECT_LT(e.max, 0.002);
    EXPECT_EQ(s.pressure.v[0], 0.0f);
    // Without an EOS no pressure is made.
    EXPECT_TRUE(bin_particles(p, meta_for(pl.dp, 0), grid, DepthMethod::column).pressure.v.empty());
  }
  {
    const Slope sl;
    ParticleSet p = sl.make();
    const double t = std::tan(sl.theta);
    make_hydrostatic(p, [&](double x, double) { return x * t + sl.vertical(); }, c0);
    const std::array<double, 6> gt{0, sl.dp, 0, sl.ly, 0, -sl.dp};
    const Grid grid = make_grid(p, sl.dp, 0, &gt, "");
    const double exact = 1000 * g * sl.vertical();
    for (const double cell : {sl.dp, 4 * sl.dp}) {
      const Grid gc = make_grid(p, sl.dp, cell, &gt, "");
      const CellState s = bin_particles(p, meta_for(sl.dp, 0), gc, DepthMethod::column, &eos);
      const Stats e = interior_error(s.pressure, sl.fx0, sl.fx1, sl.fy0, sl.fy1, cell, exact);
      std::printf("basal pressure, 30-degree slope, cell %.3f m: %d cells, error mean %.3f%% max %.3f%% "
                  "(rho g d = %.1f Pa, d vertical)\n", cell, e.cells, 100 * e.mean, 100 * e.max, exact);
      ASSERT_GT(e.cells, 40);
      // The bed is the terrain of the depth rasters (top boundary particle + dp/2, vertically),
      // dp/2 (1/cos - 1) = 0.08 dp under the DBC surface at 30 degrees: +0.37% here.
      EXPECT_LT(e.mean, 0.006);
      EXPECT_LT(e.max, 0.01);
    }
    (void)grid;
  }
}

std::string wkt_of(const std::string& crs) {
  OGRSpatialReference srs;
  srs.SetFromUserInput(crs.c_str());
  char* w = nullptr;
  srs.exportToWkt(&w);
  std::string s(w);
  CPLFree(w);
  return s;
}

void expect_raster(const fs::path& file, const std::array<double, 6>& gt, const std::string& crs) {
  SCOPED_TRACE(file.string());
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_RASTER, nullptr, nullptr, nullptr)));
  ASSERT_TRUE(ds);
  std::array<double, 6> got{};
  ASSERT_EQ(ds->GetGeoTransform(got.data()), CE_None);
  EXPECT_EQ(got, gt);  // exactly
  if (crs.empty()) {
    EXPECT_EQ(ds->GetSpatialRef(), nullptr);
  } else {
    ASSERT_NE(ds->GetSpatialRef(), nullptr);
    EXPECT_EQ(std::string(ds->GetProjectionRef()), wkt_of(crs));
  }
  GDALRasterBand* b = ds->GetRasterBand(1);
  EXPECT_EQ(b->GetRasterDataType(), GDT_Float32);
  int has = 0;
  EXPECT_EQ(b->GetNoDataValue(&has), -9999.0);
  EXPECT_TRUE(has);
  const char* layout = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
  EXPECT_STREQ(layout ? layout : "", "COG");
}

// {feature count, area attribute sum, geometry area sum}; checks the layer CRS.
std::array<double, 3> read_extent(const fs::path& file, const std::string& crs) {
  SCOPED_TRACE(file.string());
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr)));
  EXPECT_TRUE(ds);
  if (!ds) return {0, 0, 0};
  OGRLayer* l = ds->GetLayer(0);
  if (!crs.empty()) {
    OGRSpatialReference want;
    want.SetFromUserInput(crs.c_str());
    EXPECT_TRUE(l->GetSpatialRef() && l->GetSpatialRef()->IsSame(&want));
  }
  std::array<double, 3> r{0, 0, 0};
  for (auto& f : *l) {
    r[0] += 1;
    r[1] += f->GetFieldAsDouble("area_m2");
    r[2] += f->GetGeometryRef()->toPolygon()->get_Area();
    EXPECT_GT(f->GetFieldAsDouble("perimeter_m"), 0);
  }
  return r;
}

bool have_tool(const char* name) {
  return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> v;
  if (!fs::exists(dir)) return v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// A run of three snapshots on a georeferenced plane (UTM 25S): dry, flowing at 2 m/s, settled.
TEST(Export, GeoreferencedRunGivesEveryProduct) {
  GDALAllRegister();
  TempDir tmp("georef");
  Plane pl;
  pl.ox = 500000.0;
  pl.oy = 8899998.0;
  const std::string crs = "EPSG:32725";
  const std::array<double, 6> gt{500000.0, 0.05, 0, 8900000.0, 0, -0.05};
  const fs::path run = tmp.path / "run";
  fs::create_directories(run / "snapshots");
  const std::string scene = (run / "scene.yaml").string();
  std::ofstream(scene) << "dimension: 3\ndp: 0.05\ntime: {end: 2}\nparticles: snapshots/snap_0000.h5\n"
                          "eos: {c0: 20}\ngeoref:\n  crs: " << crs << "\n  geotransform: [500000, 0.05, 0, 8900000, 0, -0.05]\n";
  write_snapshot((run / "snapshots/snap_0000.h5").string(), pl.make(false), meta_for(pl.dp, 0, scene));
  write_snapshot((run / "snapshots/snap_0001.h5").string(), pl.make(true, {2, 0, 0}, 0.8), meta_for(pl.dp, 1, scene));
  ParticleSet settled = pl.make(true);
  make_hydrostatic(settled, [&](double, double) { return pl.thick; }, 20);
  write_snapshot((run / "snapshots/snap_0002.h5").string(), settled, meta_for(pl.dp, 2, scene));

  ExportOptions o;  // all products, out = RUN/products
  const ExportResult r = export_run(run.string(), o);
  const fs::path out = run / "products";
  EXPECT_EQ(r.snapshots, 3);
  EXPECT_EQ(r.grid.geotransform, gt);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // Every product but the level set (asked for by name).
  const std::vector<std::string> every = {"arrival.tif", "bed_failure_depth.tif", "deposit.tif", "erosion_depth.tif", "extent.geojson", "extent.gpkg",
                                    "max_depth.tif", "max_impact.tif", "max_pressure.tif", "max_speed.tif", "runout.json", "terrain.vtp",
                                    "volumes.csv", "volumes.h5"};
  EXPECT_EQ(files_in(out), every);
  for (const char* f : {"deposit.tif", "max_depth.tif", "max_speed.tif", "max_impact.tif", "max_pressure.tif", "arrival.tif"})
    expect_raster(out / f, gt, crs);
  const double xc = pl.ox + 1.5 + 0.01, yc = pl.oy + 1.0 + 0.01;  // inside the slab
  EXPECT_NEAR(value_at(out / "deposit.tif", xc, yc), 0.5, 0.025);
  EXPECT_NEAR(value_at(out / "max_depth.tif", xc, yc), 0.8, 0.04);
  EXPECT_NEAR(value_at(out / "max_speed.tif", xc, yc), 2.0, 1e-5);
  EXPECT_NEAR(value_at(out / "max_impact.tif", xc, yc), 4000.0, 0.5);  // rho v^2
  // Basal pressure, c0 from the scene: the settled snapshot's rho g d (the flowing one at
  // rho = rho0 reads only rho g dp/2).
  EXPECT_NEAR(value_at(out / "max_pressure.tif", xc, yc), 1000 * 9.81 * 0.5, 0.002 * 4905);
  EXPECT_EQ(value_at(out / "max_pressure.tif", pl.ox + 0.1, yc), 0.0f);
  EXPECT_EQ(value_at(out / "arrival.tif", xc, yc), 1.0f);
  EXPECT_EQ(value_at(out / "arrival.tif", pl.ox + 0.1, yc), kNodata);  // never reached
  EXPECT_EQ(value_at(out / "max_depth.tif", pl.ox + 0.1, yc), 0.0f);   // dry terrain

  for (const char* f : {"extent.gpkg", "extent.geojson"}) {
    const auto e = read_extent(out / f, crs);
    EXPECT_EQ(e[0], 1);
    EXPECT_NEAR(e[1], pl.footprint(), 0.02 * pl.footprint()) << f;
    EXPECT_NEAR(e[2], e[1], 1e-6) << f;
    std::printf("%s: area %.4f m2 for a %.4f m2 footprint (%.3f%%)\n", f, e[1], pl.footprint(),
                100 * (e[1] - pl.footprint()) / pl.footprint());
  }
  EXPECT_NEAR(r.extent_perimeter, 2 * (pl.fx1 - pl.fx0 + pl.fy1 - pl.fy0), 0.1);

  if (have_tool("gdalinfo") && have_tool("ogrinfo")) {
    const std::string log = (tmp.path / "info.txt").string();
    const std::string cmd = "gdalinfo '" + (out / "max_depth.tif").string() + "' > '" + log + "' 2>&1 && ogrinfo -so -al '" +
                            (out / "extent.gpkg").string() + "' >> '" + log + "' 2>&1 && ogrinfo -so -al '" +
                            (out / "extent.geojson").string() + "' >> '" + log + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("LAYOUT=COG"), std::string::npos) << text;
    EXPECT_NE(text.find("32725"), std::string::npos) << text;
    EXPECT_NE(text.find("area_m2"), std::string::npos) << text;
    EXPECT_NE(text.find("NoData Value=-9999"), std::string::npos) << text;
  } else {
    std::printf("gdalinfo/ogrinfo not on PATH: skipped the command-line check\n");
  }
}

// The slope slab through export_run, with a georef grid and a --crs override.
TEST(Export, SlopeExtentAreaAndCrsOverride) {
  GDALAllRegister();
  TempDir tmp("slope");
  const Slope sl;
  fs::create_directories(tmp.path / "run/snapshots");
  write_snapshot((tmp.path / "run/snapshots/snap_0000.h5").string(), sl.make(), meta_for(sl.dp, 0));
  ExportOptions o;
  o.what = {"max-depth,extent"};
  o.out_dir = (tmp.path / "out").string();
  Georef g;
  g.present = true;
  g.geotransform = {0, sl.dp, 0, sl.ly, 0, -sl.dp};
  o.georef = g;
  o.crs = "EPSG:32633";
  const ExportResult r = export_run((tmp.path / "run").string(), o);
  EXPECT_EQ(files_in(tmp.path / "out"), (std::vector<std::string>{"extent.geojson", "extent.gpkg", "max_depth.tif"}));
  expect_raster(tmp.path / "out/max_depth.tif", g.geotransform, o.crs);
  const double err = (r.extent_area - sl.footprint()) / sl.footprint();
  std::printf("30-degree slope extent: %.4f m2 for a %.4f m2 footprint (%.3f%%)\n", r.extent_area, sl.footprint(), 100 * err);
  EXPECT_LT(std::abs(err), 0.02);
  const auto e = read_extent(tmp.path / "out/extent.gpkg", o.crs);
  EXPECT_NEAR(e[1], r.extent_area, 1e-6);
}

// No scene and no --crs: local engineering coordinates, no CRS in the file, one warning.
TEST(Export, WithoutGeorefWarnsAndWritesNoCrs) {
  GDALAllRegister();
  TempDir tmp("local");
  const Plane pl;
  write_snapshot((tmp.path / "snap_0000.h5").string(), pl.make(), meta_for(pl.dp, 0, "/nonexistent/scene.yaml"));
  ExportOptions o;
  o.what = {"deposit"};
  const ExportResult r = export_run(tmp.path.string(), o);
  ASSERT_EQ(r.files.size(), 1u);
  expect_raster(r.files[0], r.grid.geotransform, "");
  bool crs_warning = false;
  for (const auto& w : r.warnings) crs_warning |= w.find("no CRS") != std::string::npos;
  EXPECT_TRUE(crs_warning);
}

// A run folder moved elsewhere: the snapshot names a scene that is not there; the scene.yaml
// beside the run stands in (georef, CRS and c0 for max-pressure).
TEST(Export, SceneBesideAMovedRun) {
  GDALAllRegister();
  TempDir tmp("moved");
  const Plane pl;
  const fs::path run = tmp.path / "run";
  fs::create_directories(run / "snapshots");
  std::ofstream(run / "scene.yaml") << "dimension: 3\ndp: 0.05\ntime: {end: 1}\nparticles: snapshots/snap_0000.h5\n"
                                       "eos: {c0: 20}\ngeoref:\n  crs: EPSG:32633\n  geotransform: [0, 0.05, 0, 2, 0, -0.05]\n";
  ParticleSet p = pl.make();
  make_hydrostatic(p, [&](double, double) { return pl.thick; }, 20);
  write_snapshot((run / "snapshots/snap_0000.h5").string(), p, meta_for(pl.dp, 0, "/elsewhere/cases/scene.yaml"));
  ExportOptions o;
  o.what = {"max-pressure"};
  const ExportResult r = export_run(run.string(), o);
  ASSERT_EQ(r.files.size(), 1u);
  expect_raster(r.files[0], {0, 0.05, 0, 2, 0, -0.05}, "EPSG:32633");
  EXPECT_NEAR(value_at(r.files[0], 1.51, 1.01), 1000 * 9.81 * pl.thick, 0.002 * 4905);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Export, BadInputsAreClearErrorsAndWriteNothing) {
  GDALAllRegister();
  TempDir tmp("bad");
  const fs::path out = tmp.path / "out";
  ExportOptions o;
  o.out_dir = out.string();

  // Empty run folder.
  fs::create_directories(tmp.path / "empty/snapshots");
  std::string msg = error_of([&] { export_run((tmp.path / "empty").string(), o); });
  EXPECT_NE(msg.find("no snapshots"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  // A folder that is not there.
  msg = error_of([&] { export_run((tmp.path / "missing").string(), o); });
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

  // A truncated snapshot after a good one.
  const Plane pl;
  const fs::path run = tmp.path / "run";
  fs::create_directories(run / "snapshots");
  write_snapshot((run / "snapshots/snap_0000.h5").string(), pl.make(), meta_for(pl.dp, 0));
  write_snapshot((run / "snapshots/snap_0001.h5").string(), pl.make(), meta_for(pl.dp, 1));
  const fs::path bad = run / "snapshots/snap_0001.h5";
  fs::resize_file(bad, fs::file_size(bad) / 2);
  msg = error_of([&] { export_run(run.string(), o); });
  EXPECT_NE(msg.find("snap_0001.h5"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));

  // Unknown product: names it and lists the valid ones.
  fs::remove(bad);
  o.what = {"deposit,max-velocity"};
  msg = error_of([&] { export_run(run.string(), o); });
  EXPECT_NE(msg.find("max-velocity"), std::string::npos) << msg;
  EXPECT_NE(msg.find("deposit, max-depth, max-speed, max-impact, max-pressure, arrival, extent"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  // max-pressure asked for without a scene (c0 unknown): an error; in the default set, a warning.
  o.what = {"max-pressure"};
  msg = error_of([&] { export_run(run.string(), o); });
  EXPECT_NE(msg.find("max-pressure"), std::string::npos) << msg;
  EXPECT_NE(msg.find("c0"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  // An unreadable CRS.
  o.what = {};
  o.crs = "EPSG:99999999";
  msg = error_of([&] { export_run(run.string(), o); });
  EXPECT_NE(msg.find("EPSG:99999999"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_THROW(depth_method_from_name("level-set"), InputError);
  o.crs = "";
  o.what = {"deposit,max-pressure"};
  GaugeEos eos(20);
  o.eos = eos;  // a library caller's EOS instead of the scene's
  const ExportResult given = export_run(run.string(), o);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"deposit.tif", "max_pressure.tif"}));
  fs::remove_all(out);
  o.eos.reset();
  o.what = {};
  const ExportResult all = export_run(run.string(), o);
  bool skipped = false;
  for (const auto& w : all.warnings) skipped |= w.find("max-pressure") != std::string::npos;
  EXPECT_TRUE(skipped);
  EXPECT_FALSE(fs::exists(out / "max_pressure.tif"));
  EXPECT_TRUE(fs::exists(out / "max_depth.tif"));
}

}  // namespace
}  // namespace sekiryu::post
