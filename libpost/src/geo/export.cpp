// Hazard products over a run's snapshots and their GDAL writers (docs/products.md).
#include "sekiryu/post/export.h"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "../format.h"
#include "gdal_setup.h"
#include "sekiryu/post/files.h"
#include "sekiryu/post/gauges.h"
#include "sekiryu/post/level_set.h"
#include "sekiryu/post/process.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/post/runout.h"
#include "sekiryu/post/vtk_writer.h"
#include "sekiryu/post/volumes.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/run.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {

namespace fs = std::filesystem;

const std::vector<ProductInfo>& products() {
  static const std::vector<ProductInfo> list = {
      {"deposit", "deposit.tif", "m", "flow depth in the last snapshot"},
      {"max-depth", "max_depth.tif", "m", "maximum flow depth over all snapshots where the cell counts as flow"},
      {"max-speed", "max_speed.tif", "m/s", "maximum smoothed depth-averaged speed where the cell counts as flow"},
      {"max-impact", "max_impact.tif", "Pa", "maximum smoothed rho v^2 where the cell counts as flow"},
      {"max-pressure", "max_pressure.tif", "Pa",
       "maximum basal (bed-level) flow pressure where the cell counts as flow: bottom fluid layer, extrapolated to the bed"},
      {"arrival", "arrival.tif", "s", "first snapshot time at which the cell counts as flow (nodata: never)"},
      {"extent", "extent.gpkg, extent.geojson", "m2, m", "cells whose depth, while flow, exceeded the threshold, as polygons"},
      {"erosion-depth", "erosion_depth.tif", "m",
       "bed lowering by the flow: entrained bed particles by the cell they started in, x dp^3 / cell area"},
      {"bed-failure-depth", "bed_failure_depth.tif", "m",
       "bed lowering by bed failure (released with nothing moving on them), as erosion-depth"},
      {"max-pore-pressure", "max_pore_pressure.tif", "Pa",
       "maximum basal pore-water pressure p_w where the cell counts as flow: bottom fluid layer (runs whose snapshots carry "
       "pore_pressure)"},
      {"max-liquefaction", "max_liquefaction.tif", "1",
       "maximum liquefaction ratio p_w / p of the bottom fluid layer where the cell counts as flow (runs whose snapshots "
       "carry pore_pressure)"},
      {"runout", "runout.json", "m, m2, deg",
       "run-out length, drop and travel angle from the release's apex to the farthest extent cell and to the last "
       "snapshot's flow; deposit area and depth"},
      {"volumes", "volumes.csv, volumes.h5", "m3", "fluid, source, entrained, held bed, moving, deposited, by material"},
      {"terrain", "terrain.vtp", "m", "the terrain (top boundary particles + dp/2) as a ParaView surface"},
#ifdef SEKIRYU_HAVE_VDB
      {"level-set", "flow_<snapshot>.vdb", "m", "OpenVDB level set of the flow surface (spheres of radius dp)"},
#endif
      {"gauges", "gauges_<name>.csv, gauges.h5", "Pa, m/s, m, N, m3/s", "the gauges the scene declares (points, walls, sections)"},
  };
  return list;
}

std::vector<std::string> parse_products(const std::string& csv) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(csv);
  auto valid = [] {
    std::string s;
    for (const auto& p : products()) s += (s.empty() ? "" : ", ") + std::string(p.name);
    return s;
  };
  while (std::getline(is, item, ',')) {
    item.erase(std::remove_if(item.begin(), item.end(), [](unsigned char ch) { return std::isspace(ch); }), item.end());
    if (item.empty()) continue;
    const bool known = std::any_of(products().begin(), products().end(), [&](const ProductInfo& p) { return item == p.name; });
    if (!known) throw InputError("unknown product '" + item + "'; valid: " + valid());
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  }
  // The default set leaves out the level set: ~8 us per fluid particle on a 2-core CPU
  // (70 s at 10 M particles), so it is asked for by name.
  if (out.empty())
    for (const auto& p : products())
      if (std::string(p.name) != "level-set") out.emplace_back(p.name);
  return out;
}

namespace {

using detail::gdal_error;
using detail::gdal_init;

struct SrsHolder {
  OGRSpatialReference srs;
  bool set = false;
};

SrsHolder make_srs(const std::string& crs) {
  SrsHolder h;
  if (crs.empty()) return h;
  h.srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRErr err;
  std::string why;
  {
    const detail::QuietGdal quiet;
    err = h.srs.SetFromUserInput(crs.c_str());
    why = CPLGetLastErrorMsg();
  }
  if (err != OGRERR_NONE)
    throw InputError("CRS '" + crs + "' is not one GDAL reads" + (why.empty() ? std::string() : " (" + why + ")"));
  h.set = true;
  return h;
}

void write_cog_to(const std::string& file, const Raster& r) {
  gdal_init();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!mem || !cog) throw std::runtime_error("GDAL lacks the MEM or COG driver");
  std::unique_ptr<GDALDataset> src(mem->Create("", r.grid.nx, r.grid.ny, 1, GDT_Float32, nullptr));
  if (!src) throw std::runtime_error(gdal_error("cannot create an in-memory raster"));
  std::array<double, 6> gt = r.grid.geotransform;
  src->SetGeoTransform(gt.data());
  const SrsHolder h = make_srs(r.grid.crs);
  if (h.set) src->SetSpatialRef(&h.srs);
  for (const auto& [key, value] : r.tags) src->SetMetadataItem(key.c_str(), value.c_str());
  GDALRasterBand* band = src->GetRasterBand(1);
  band->SetNoDataValue(kNodata);
  if (band->RasterIO(GF_Write, 0, 0, r.grid.nx, r.grid.ny, const_cast<float*>(r.v.data()), r.grid.nx, r.grid.ny,
                     GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error(gdal_error("cannot fill the in-memory raster"));
  const char* opts[] = {"COMPRESS=DEFLATE", "PREDICTOR=YES", nullptr};
  std::unique_ptr<GDALDataset> out(cog->CreateCopy(file.c_str(), src.get(), FALSE, const_cast<char**>(opts), nullptr, nullptr));
  if (!out) throw std::runtime_error(gdal_error("cannot write " + file));
  out.reset();  // closes and flushes
}

// Polygons of r > threshold in an in-memory layer (field "value").
struct Polygons {
  std::unique_ptr<GDALDataset> ds;
  OGRLayer* layer = nullptr;
};

Polygons polygonize(const Raster& r, double threshold, const SrsHolder& srs) {
  gdal_init();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* vmem = GetGDALDriverManager()->GetDriverByName("Memory");
  if (!mem || !vmem) throw std::runtime_error("GDAL lacks the MEM or Memory driver");
  std::unique_ptr<GDALDataset> mask(mem->Create("", r.grid.nx, r.grid.ny, 1, GDT_Byte, nullptr));
  std::vector<GByte> m(r.v.size());
  for (size_t i = 0; i < m.size(); ++i) m[i] = (r.v[i] != kNodata && r.v[i] > threshold) ? 1 : 0;
  std::array<double, 6> gt = r.grid.geotransform;
  mask->SetGeoTransform(gt.data());
  GDALRasterBand* band = mask->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, r.grid.nx, r.grid.ny, m.data(), r.grid.nx, r.grid.ny, GDT_Byte, 0, 0) != CE_None)
    throw std::runtime_error(gdal_error("cannot fill the extent mask"));
  Polygons p;
  p.ds.reset(vmem->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  p.layer = p.ds->CreateLayer("extent", srs.set ? const_cast<OGRSpatialReference*>(&srs.srs) : nullptr, wkbPolygon, nullptr);
  OGRFieldDefn value("value", OFTInteger);
  p.layer->CreateField(&value);
  if (GDALPolygonize(band, band, p.layer, 0, nullptr, nullptr, nullptr) != CE_None)
    throw std::runtime_error(gdal_error("polygonising the extent failed"));
  return p;
}

double perimeter_of(const OGRGeometry* g) {
  if (const auto* poly = dynamic_cast<const OGRPolygon*>(g)) {
    double s = 0;
    for (const OGRLinearRing* ring : *poly) s += ring->get_Length();
    return s;
  }
  return 0;
}

std::pair<double, double> write_extent_to(const std::string& file, const std::string& driver_name, const Raster& r,
                                          double threshold) {
  const SrsHolder srs = make_srs(r.grid.crs);
  Polygons p = polygonize(r, threshold, srs);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(driver_name.c_str());
  if (!drv) throw std::runtime_error("GDAL lacks the " + driver_name + " driver");
  std::unique_ptr<GDALDataset> out(drv->Create(file.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!out) throw std::runtime_error(gdal_error("cannot create " + file));
  OGRLayer* layer = out->CreateLayer("extent", srs.set ? const_cast<OGRSpatialReference*>(&srs.srs) : nullptr, wkbPolygon, nullptr);
  if (!layer) throw std::runtime_error(gdal_error("cannot create the extent layer in " + file));
  OGRFieldDefn area("area_m2", OFTReal), perim("perimeter_m", OFTReal);
  layer->CreateField(&area);
  layer->CreateField(&perim);
  double total_a = 0, total_p = 0;
  p.layer->ResetReading();
  const bool transaction = out->StartTransaction() == OGRERR_NONE;
  for (auto& f : *p.layer) {
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g) continue;
    const double a = g->toPolygon()->get_Area(), per = perimeter_of(g);
    total_a += a;
    total_p += per;
    OGRFeature feat(layer->GetLayerDefn());
    feat.SetGeometry(g);
    feat.SetField("area_m2", a);
    feat.SetField("perimeter_m", per);
    if (layer->CreateFeature(&feat) != OGRERR_NONE) throw std::runtime_error(gdal_error("cannot write a polygon to " + file));
  }
  if (transaction && out->CommitTransaction() != OGRERR_NONE) throw std::runtime_error(gdal_error("cannot commit " + file));
  out.reset();
  return {total_a, total_p};
}

std::string extent_driver(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".gpkg") return "GPKG";
  if (ext == ".geojson" || ext == ".json") return "GeoJSON";
  throw InputError("extent file '" + path + "': expected .gpkg or .geojson");
}

}  // namespace

void write_cog(const std::string& path, const Raster& r) {
  const std::string tmp = temp_path(path);
  try {
    write_cog_to(tmp, r);
    publish(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

std::pair<double, double> write_extent(const std::string& path, const Raster& r, double threshold) {
  const std::string drv = extent_driver(path), tmp = temp_path(path);
  try {
    const auto res = write_extent_to(tmp, drv, r, threshold);
    publish(tmp, path);
    return res;
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

ExportResult export_run(const std::string& run_dir, const ExportOptions& opt) {
  ExportResult res;
  auto warn = [&](const std::string& w) {
    res.warnings.push_back(w);
    if (opt.warning) opt.warning(w);
  };
  auto log = [&](const std::string& s) { if (opt.log) opt.log(s); };
  // `asked`: the products named (an error when one cannot be made), as against the default set a
  // blank list stands for (those are left out with a warning, or silently).
  std::vector<std::string> what, asked;
  for (const auto& w : opt.what) {
    const auto one = parse_products(w);
    const bool by_name = w.find_first_not_of(" ,\t\r\n") != std::string::npos;
    for (const auto& x : one) {
      if (std::find(what.begin(), what.end(), x) == what.end()) what.push_back(x);
      if (by_name) asked.push_back(x);
    }
  }
  if (what.empty()) what = parse_products("");
  auto wants = [&](const char* name) { return std::find(what.begin(), what.end(), name) != what.end(); };
  auto named = [&](const char* name) { return std::find(asked.begin(), asked.end(), name) != asked.end(); };
  // The products that need the run's EOS (pressure from density).
  static constexpr const char* kNeedsEos[] = {"max-pressure", "max-pore-pressure", "max-liquefaction"};
  auto wants_eos = [&] { return std::any_of(std::begin(kNeedsEos), std::end(kNeedsEos), wants); };
  if (opt.threshold && (!(*opt.threshold >= 0) || !std::isfinite(*opt.threshold)))
    throw InputError("threshold " + std::to_string(*opt.threshold) + " m: expected >= 0");
  double threshold = opt.threshold.value_or(0.0);  // fixed on the first snapshot
  if (opt.cell < 0 || !std::isfinite(opt.cell)) throw InputError("cell " + std::to_string(opt.cell) + " m: expected > 0");
  if (!opt.crs.empty()) make_srs(opt.crs);  // an unreadable CRS fails before any work

  const std::vector<std::string> snaps = list_snapshots(run_dir);
  // Level sets: the chosen snapshot numbers (NNNN of snap_NNNN.h5), else the last.
  std::vector<size_t> level_set_at;
  if (opt.level_sets.empty()) {
    level_set_at.push_back(snaps.size() - 1);
  } else {
    for (const int n : opt.level_sets) {
      size_t at = snaps.size();
      for (size_t k = 0; k < snaps.size(); ++k)
        if (std::strtol(fs::path(snaps[k]).stem().string().c_str() + 5, nullptr, 10) == n) at = k;
      if (at == snaps.size()) throw InputError("--level-sets " + std::to_string(n) + ": no such snapshot in " + run_dir);
      level_set_at.push_back(at);
    }
  }
  bool gauges = false;
  std::optional<GaugeEos> eos = opt.eos;
  Grid grid;
  Raster deposit, max_depth, max_speed, max_impact, max_pressure, arrival, erosion, failure;
  Raster max_pore, max_liquefaction;  // runs whose snapshots carry pore_pressure only
  double dp = 0;
  // Erosion: the cell each held bed particle of the first snapshot started in, by id.
  std::vector<long> bed_cell;
  Raster terrain0;
  RunoutSeries runout;
  std::vector<std::string> volume_warnings;
  std::optional<VolumeSeries> volumes;
  if (wants("volumes")) volumes.emplace(VolumeOptions{}, &volume_warnings);
  // One pass over the snapshots: the rasters and volumes here, the scene's gauges and the
  // level sets' snapshots as stages beside them.
  std::optional<GaugeSeries> gauge_series;
  FunctionStage products([&](size_t k, const std::string&, const SnapshotMeta& meta, const ParticleSet& p) {
    if (k == 0) {
      // Scene gauges are checked (parsed, inside the domain) before any snapshot is binned,
      // with the first snapshot (read once, here).
      const bool constants = meta.run.present;  // the snapshot carries what products need
      if (wants("gauges")) {
        if (!constants && (meta.scene_file.empty() || !fs::exists(meta.scene_file))) {
          if (named("gauges")) throw InputError("gauges: the run's scene file '" + meta.scene_file + "' is not there");
        } else {
          const RunGauges g = run_gauges(snaps[k], meta, p);
          gauges = !g.set.empty();
          if (gauges) gauge_series.emplace(g.set, g.eos, GaugeOutput{true, true});
        }
      }
      // Pore-pressure products: only for runs whose snapshots carry the transported field (the
      // first snapshot decides); for others they are left out silently (an error when named).
      for (const char* name : {"max-pore-pressure", "max-liquefaction"}) {
        if (!wants(name) || !p.pore_pressure.empty()) continue;
        if (named(name))
          throw InputError(std::string(name) + ": the run's snapshots carry no pore_pressure (no material transports "
                           "pore pressure, materials[].pore_pressure)");
        what.erase(std::find(what.begin(), what.end(), std::string(name)));
      }
      // Pressure needs the run's EOS: the snapshot's run constants, the caller's, or (a snapshot
      // written without constants) the scene's.
      if (wants_eos() && !eos) eos = eos_from_meta(meta);
      if (wants_eos() && !eos) {
        std::string why;
        if (meta.scene_file.empty() || !fs::exists(meta.scene_file)) {
          why = "the run's scene file '" + meta.scene_file + "' is not there: the speed of sound c0 is unknown";
        } else {
          try {
            eos = eos_from_scene(load_scene(meta.scene_file), p);
          } catch (const InputError& e) {
            why = e.what();
          }
        }
        if (!eos)
          for (const char* name : kNeedsEos) {
            if (!wants(name)) continue;
            if (named(name)) throw InputError(std::string(name) + ": " + why);
            warn(std::string(name) + ": " + why + "; not written");
            what.erase(std::find(what.begin(), what.end(), std::string(name)));
          }
      }
      if (meta.dimension != 3)
        throw InputError(snaps[k] + ": a " + std::to_string(meta.dimension) + "-D run has no map products (3-D only)");
      dp = meta.dp;
      std::optional<Georef> geo = opt.georef;
      if (!geo && constants) {
        if (meta.run.georef) geo = Georef{true, meta.run.crs, meta.run.geotransform};
      } else if (!geo && !meta.scene_file.empty()) {
        if (fs::exists(meta.scene_file)) {
          const SceneConfig scene = load_scene(meta.scene_file);
          if (scene.georef.present) geo = scene.georef;
        } else {
          warn("the run's scene file '" + meta.scene_file + "' is not there; its georef (if any) is unknown");
        }
      }
      if (geo && !geo->present) geo.reset();
      std::string crs = opt.crs.empty() ? (geo ? geo->crs : std::string()) : opt.crs;
      if (crs.empty())
        warn("no CRS: products are in the run's local engineering coordinates (x, y in metres) and carry no CRS; "
             "pass --crs to assign one");
      // A scene may use a CRS GDAL cannot read; say so before reading the other snapshots.
      if (!crs.empty()) make_srs(crs);
      grid = make_grid(p, dp, opt.cell, geo ? &geo->geotransform : nullptr, crs);
      if (opt.cell > 0 && geo)
        warn("--cell " + std::to_string(opt.cell) + " m replaces the georef cell: products keep its origin "
             "but no longer match the DTM grid cell for cell");
      if (std::abs(grid.geotransform[1]) < dp * (1 - 1e-9))
        warn("cell " + std::to_string(std::abs(grid.geotransform[1])) + " m is finer than dp " + std::to_string(dp) +
             " m: cells without a boundary particle are nodata");
      res.grid = grid;
      deposit = max_depth = max_speed = max_impact = max_pressure = arrival = erosion = failure = Raster(grid);
      if (wants("max-pore-pressure") || wants("max-liquefaction")) max_pore = max_liquefaction = Raster(grid);
      if (wants("erosion-depth") || wants("bed-failure-depth"))
        for (size_t i = 0; i < p.size(); ++i) {
          if (p.kind[i] != uint8_t(Kind::bed)) continue;
          if (p.id[i] >= bed_cell.size()) bed_cell.resize(size_t(p.id[i]) + 1, -1);
          bed_cell[p.id[i]] = grid.index(p.pos[i].x, p.pos[i].y);
        }
      log("grid: " + std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " cells of " +
          std::to_string(std::abs(grid.geotransform[1])) + " m");
    }
    const CellState s = bin_particles(p, meta, grid, opt.method, wants_eos() ? &*eos : nullptr);
    const bool pore = !s.pore_pressure.v.empty() && !max_pore.v.empty();
    if (k == 0) {
      threshold = opt.threshold.value_or(automatic_flow_threshold(s));
      res.threshold = threshold;
      res.smoothing_radius = s.smoothing_radius;
      if (opt.threshold && *opt.threshold < 2 * s.one_particle_depth)
        warn("threshold " + std::to_string(*opt.threshold) + " m is below two particles' worth of smoothed depth (" +
             std::to_string(2 * s.one_particle_depth) + " m at dp " + std::to_string(dp) + " m and this cell): "
             "single particles can count as flow and set the maxima");
      log("flow: smoothed depth > " + std::to_string(threshold) + " m (" + (opt.threshold ? "given" : "automatic") +
          "; 2-D Wendland smoothing over " + std::to_string(s.smoothing_radius) + " m)");
    }
    for (size_t c = 0; c < grid.size(); ++c) {
      const float d = s.depth.v[c];
      if (d == kNodata) continue;
      // Flow by the smoothed depth, maxima from the smoothed fields: a lone particle (a splash,
      // a runaway) neither counts as flow nor sets a maximum.
      const bool flowing = s.flow_depth.v[c] > threshold;
      const float u = flowing ? s.flow_speed.v[c] : 0.0f;
      const float q = flowing ? s.flow_density.v[c] * u * u : 0.0f;
      max_depth.v[c] = std::max(max_depth.v[c], flowing ? d : 0.0f);  // kNodata is below every depth
      max_speed.v[c] = std::max(max_speed.v[c], u);
      max_impact.v[c] = std::max(max_impact.v[c], q);
      if (!s.pressure.v.empty()) max_pressure.v[c] = std::max(max_pressure.v[c], flowing ? std::max(0.0f, s.pressure.v[c]) : 0.0f);
      if (pore) {
        max_pore.v[c] = std::max(max_pore.v[c], flowing ? std::max(0.0f, s.pore_pressure.v[c]) : 0.0f);
        max_liquefaction.v[c] = std::max(max_liquefaction.v[c], flowing ? std::max(0.0f, s.liquefaction.v[c]) : 0.0f);
      }
      if (flowing && arrival.v[c] == kNodata) arrival.v[c] = float(meta.time);
    }
    if (k == 0) terrain0 = s.terrain;
    if (wants("runout")) runout.add(s, meta.time, threshold);
    if (k == 0)
      for (size_t c = 0; c < grid.size(); ++c) erosion.v[c] = failure.v[c] = s.depth.v[c] == kNodata ? kNodata : 0.0f;
    if (k + 1 == snaps.size()) {
      deposit = s.depth;
      // A bed particle that yielded is fluid for good: the last snapshot holds all erosion but
      // that which left the run (outflow.csv lists it).
      const float per = float(dp * dp * dp / grid.cell_area());
      // Its group says how it left: entrained by the flow, or bed failure (BedRelease).
      if (wants("erosion-depth") || wants("bed-failure-depth")) {
        std::vector<uint8_t> here(bed_cell.size(), 0);
        auto add = [&](uint32_t id, bool failed) {
          const long c = bed_cell[id];
          Raster& r = failed ? failure : erosion;
          if (c >= 0 && r.v[size_t(c)] != kNodata) r.v[size_t(c)] += per;
        };
        for (size_t i = 0; i < p.size(); ++i) {
          if (p.kind[i] != uint8_t(Kind::fluid) || p.id[i] >= bed_cell.size()) continue;
          here[p.id[i]] = 1;
          add(p.id[i], p.group[i] == uint8_t(BedRelease::failed));
        }
        // Eroded flow that left the run (outflow.csv) lowered the bed too.
        for (const OutflowRow& r : read_outflow_csv((fs::path(run_dir) / "outflow.csv").string()))
          if ((r.release == "entrained" || r.release == "bed_failure") && r.id < bed_cell.size() && !here[r.id])
            add(r.id, r.release == "bed_failure");
      }
    }
    log("read " + snaps[k] + " (t = " + std::to_string(meta.time) + " s, " + std::to_string(p.size()) + " particles)");
  });
  FunctionStage series_stage([&](size_t k, const std::string& snap, const SnapshotMeta& m, const ParticleSet& p) {
    if (gauge_series) gauge_series->add(k, snap, m, p);
    if (volumes) volumes->add(k, snap, m, p);
  });
#ifdef SEKIRYU_HAVE_VDB
  // The level sets' snapshots, kept from the pass (written with the other products below).
  std::vector<std::pair<SnapshotMeta, ParticleSet>> level_set_state(level_set_at.size());
  FunctionStage level_set_stage([&](size_t k, const std::string&, const SnapshotMeta& m, const ParticleSet& p) {
    if (!wants("level-set")) return;
    for (size_t q = 0; q < level_set_at.size(); ++q)
      if (level_set_at[q] == k) level_set_state[q] = {m, p};
  });
  process_snapshots(snaps, {&products, &series_stage, &level_set_stage});
#else
  process_snapshots(snaps, {&products, &series_stage});
#endif
  for (const std::string& w : volume_warnings) warn(w);
  res.snapshots = int(snaps.size());

  // Every product goes to a temporary name first; only when all are written are they renamed.
  const fs::path out = opt.out_dir.empty() ? fs::path(run_dir) / "products" : fs::path(opt.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError("cannot create the output folder '" + out.string() + "': " + ec.message());
  std::vector<std::pair<std::string, std::string>> staged;  // tmp, final
  try {
    // Each raster states how it was made (GDAL metadata, `gdalinfo` shows it).
    auto raster = [&](const char* name, const char* file, Raster r,
                      const std::vector<std::pair<std::string, std::string>>& extra = {}) {
      if (!wants(name)) return;
      r.tags = {{"SEKIRYU_PRODUCT", name},
                {"SEKIRYU_DEPTH_METHOD", opt.method == DepthMethod::column ? "column" : "surface"},
                {"SEKIRYU_FLOW_THRESHOLD_M", detail::num(threshold)},
                {"SEKIRYU_FLOW_THRESHOLD", opt.threshold ? "given" : "automatic (max of 0.1 m and two particles' worth)"},
                {"SEKIRYU_FLOW_CRITERION", "fluid volume smoothed with a 2-D Wendland C2 kernel, depth > threshold"},
                {"SEKIRYU_SMOOTHING_RADIUS_M", detail::num(res.smoothing_radius)}};
      r.tags.insert(r.tags.end(), extra.begin(), extra.end());
      const std::string path = (out / file).string();
      staged.emplace_back(temp_path(path), path);
      write_cog_to(staged.back().first, r);
    };
    raster("deposit", "deposit.tif", deposit);
    raster("max-depth", "max_depth.tif", max_depth);
    raster("max-speed", "max_speed.tif", max_speed);
    raster("max-impact", "max_impact.tif", max_impact);
    raster("max-pressure", "max_pressure.tif", max_pressure);
    raster("arrival", "arrival.tif", arrival);
    raster("erosion-depth", "erosion_depth.tif", erosion);
    raster("bed-failure-depth", "bed_failure_depth.tif", failure);
    // The pore-pressure rasters also say what they hold (docs/products.md, "Maximum pore pressure
    // and liquefaction ratio").
    const char* layer = "the bottom fluid layer of the cell (-dp/2 <= z - bed < dp), volume-weighted (V_i = m_i / rho_i)";
    raster("max-pore-pressure", "max_pore_pressure.tif", max_pore,
           {{"SEKIRYU_QUANTITY", "maximum over the snapshots of the basal pore-water pressure p_w where the cell counts "
                                 "as flow (0 elsewhere on the terrain)"},
            {"SEKIRYU_UNIT", "Pa"},
            {"SEKIRYU_METHOD", std::string("mean of the transported p_w (snapshot dataset pore_pressure) over ") + layer +
                                   "; not extrapolated to the bed; negative values never raise the maximum"}});
    raster("max-liquefaction", "max_liquefaction.tif", max_liquefaction,
           {{"SEKIRYU_QUANTITY", "maximum over the snapshots of the liquefaction ratio p_w / p at the base of the flow "
                                 "where the cell counts as flow (0 elsewhere on the terrain)"},
            {"SEKIRYU_UNIT", "1"},
            {"SEKIRYU_METHOD", std::string("sum V_i p_w_i / sum V_i p_i over ") + layer +
                                   ", p_i the particle's Tait pressure, neither extrapolated; 0 where sum V_i p_i <= 0; "
                                   "1 in a free liquid; above 1 where p_w exceeds p"}});
    if (wants("terrain")) {
      const std::string path = (out / "terrain.vtp").string();
      staged.emplace_back(temp_path(path), path);
      write_terrain_vtp(staged.back().first, terrain0);
    }
#ifdef SEKIRYU_HAVE_VDB
    if (wants("level-set"))
      for (size_t q = 0; q < level_set_at.size(); ++q) {
        const size_t k = level_set_at[q];
        const auto& [m, p] = level_set_state[q];
        const std::string path = (out / ("flow_" + fs::path(snaps[k]).stem().string().substr(5) + ".vdb")).string();
        staged.emplace_back(temp_path(path), path);
        const LevelSetInfo li = write_flow_level_set(staged.back().first, p, m);
        log("level set " + path + ": " + std::to_string(li.active_voxels) + " active voxels of " +
            std::to_string(li.voxel) + " m from " + std::to_string(li.particles) + " particles");
      }
#endif
    if (wants("volumes")) {
      for (const char* file : {"volumes.csv", "volumes.h5"}) {
        const std::string path = (out / file).string();
        staged.emplace_back(temp_path(path), path);
        if (std::string(file).ends_with(".csv")) write_csv(staged.back().first, volumes->table());
        else write_h5(staged.back().first, {volumes->table()});
      }
    }
    if (wants("runout")) {
      res.runout = runout.result();
      if (!res.runout->released)
        warn("runout: no cell of any snapshot reached the threshold " + std::to_string(threshold) +
             " m: there is no release to measure the run-out from");
      const std::string path = (out / "runout.json").string();
      staged.emplace_back(temp_path(path), path);
      write_text(staged.back().first, runout_json(*res.runout, threshold));
    }
    if (wants("extent")) {
      for (const char* file : {"extent.gpkg", "extent.geojson"}) {
        const std::string path = (out / file).string();
        staged.emplace_back(temp_path(path), path);
        const auto [a, per] = write_extent_to(staged.back().first, extent_driver(path), max_depth, threshold);
        res.extent_area = a;
        res.extent_perimeter = per;
      }
      if (res.extent_area == 0) warn("no cell reached the threshold " + std::to_string(threshold) + " m: the extent is empty");
    }
    for (const auto& [tmp, path] : staged) {
      publish(tmp, path);
      res.files.push_back(path);
    }
    if (gauges)
      for (const auto& f : gauge_series->write(out.string())) res.files.push_back(f);
  } catch (...) {
    for (const auto& [tmp, path] : staged) fs::remove(tmp, ec);
    throw;
  }
  return res;
}

}  // namespace sekiryu::post
