// Volume time series and the erosion-depth raster on a synthetic two-snapshot run with known
// answers: a source slab that comes to rest and an erodible bed whose top two layers over half
// its area are entrained and carried 1.2 m downstream.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "post/band.h"
#include "post/synthetic.h"
#include "sekiryu/post/export.h"
#include "sekiryu/post/volumes.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace {

constexpr double kDp = 0.05, kV = kDp * kDp * kDp;

// Terrain [0, 3] x [0, 2]; source (material 0) 10 x 20 x 4 particles at x in [0.1, 0.6];
// bed (material 1, held) 20 x 20 x 4 over [1, 2] x [0.5, 1.5]. `eroded`: the bed's layers 2-3
// over x < 1.5 (10 x 20 x 2 = 400 particles) are fluid, moved to x + 1.2, at 0.5 m/s, and the
// source is at rest.
ParticleSet make_run(bool eroded) {
  Plane pl;
  pl.dp = kDp;
  ParticleSet p = pl.make(false);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 10; ++i)
      for (int k = 0; k < 4; ++k)
        add(p, {0.1 + (i + 0.5) * kDp, 0.5 + (j + 0.5) * kDp, (k + 0.5) * kDp}, Kind::fluid,
            eroded ? Vec3f{0, 0, 0} : Vec3f{1, 0, 0}, 0);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i)
      for (int k = 0; k < 4; ++k) {
        const double x = 1.0 + (i + 0.5) * kDp, y = 0.5 + (j + 0.5) * kDp, z = (k + 0.5) * kDp;
        if (eroded && k >= 2 && x < 1.5) add(p, {x + 1.2, y, z}, Kind::fluid, {0.5f, 0, 0}, 1);
        else add(p, {x, y, z}, Kind::bed, {0, 0, 0}, 1);
      }
  return p;
}

struct ErodedRun {
  TempDir tmp{"volumes"};
  fs::path dir = tmp.path / "run";
  // failed_south: the eroded particles that started at y < 1 left by bed failure (group 2).
  explicit ErodedRun(bool failed_south = false) {
    fs::create_directories(dir / "snapshots");
    const std::string scene = (dir / "scene.yaml").string();
    std::ofstream(scene) << "dimension: 3\ndp: 0.05\ntime: {end: 2}\nparticles: snapshots/snap_0000.h5\n"
                            "materials:\n  - name: debris\n  - name: bed\n    rheology: bingham\n    tau_y: 50\n    erodible: true\n";
    write_snapshot((dir / "snapshots/snap_0000.h5").string(), make_run(false), meta_for(kDp, 0, scene));
    ParticleSet last = make_run(true);
    if (failed_south)
      for (size_t i = 0; i < last.size(); ++i)
        if (last.kind[i] == uint8_t(Kind::fluid) && last.material[i] == 1 && last.pos[i].y < 1.0)
          last.group[i] = uint8_t(BedRelease::failed);
    write_snapshot((dir / "snapshots/snap_0001.h5").string(), last, meta_for(kDp, 1, scene));
  }
};

TEST(Volumes, SourceEntrainedBedAndDeposit) {
  const ErodedRun run;
  std::vector<std::string> warnings;
  const Table t = volume_series(run.dir.string(), {}, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  const std::vector<std::string> cols = {"time_s",    "fluid_m3",     "source_m3",       "entrained_m3", "bed_failure_m3",
                                         "bed_held_m3", "moving_m3", "deposited_m3", "left_m3", "inflow_m3", "fluid_debris_m3", "fluid_bed_m3",
                                         "left_debris_m3", "left_bed_m3"};
  EXPECT_EQ(t.columns, cols);
  ASSERT_EQ(t.rows.size(), 2u);
  const std::vector<double> r0 = {0, 800 * kV, 800 * kV, 0, 0, 1600 * kV, 800 * kV, 0, 0, 0, 800 * kV, 0, 0, 0};
  const std::vector<double> r1 = {1, 1200 * kV, 800 * kV, 400 * kV, 0, 1200 * kV, 400 * kV, 800 * kV, 0, 0, 800 * kV, 400 * kV, 0, 0};
  for (size_t c = 0; c < cols.size(); ++c) {
    EXPECT_NEAR(t.rows[0][c], r0[c], 1e-12) << cols[c];
    EXPECT_NEAR(t.rows[1][c], r1[c], 1e-12) << cols[c];
  }
  // Without materials nothing is erodible: every fluid particle is source.
  VolumeOptions none;
  none.names = {"a", "b"};
  none.erodible = {false, false};
  const Table u = volume_series(run.dir.string(), none);
  EXPECT_NEAR(u.rows[1][2], 1200 * kV, 1e-12);
  EXPECT_NEAR(u.rows[1][3], 0, 1e-12);
}

TEST(Volumes, ErosionDepthRasterAndFilesFromExport) {
  const ErodedRun run;
  ExportOptions o;
  o.what = {"erosion-depth,volumes"};
  o.out_dir = (run.tmp.path / "out").string();
  const ExportResult r = export_run(run.dir.string(), o);
  ASSERT_EQ(r.files.size(), 3u);
  const Band b = read_band(run.tmp.path / "out/erosion_depth.tif");
  double eroded_volume = 0;
  int two_layers = 0;
  for (int row = 0; row < b.ny; ++row)
    for (int c = 0; c < b.nx; ++c) {
      const double x = b.x(c), y = b.y(row);
      const float e = b.v[size_t(row) * b.nx + c];
      const bool in = x > 1.0 && x < 1.5 && y > 0.5 && y < 1.5;
      ASSERT_NE(e, kNodata) << x << ", " << y;  // the whole grid is terrain
      EXPECT_NEAR(e, in ? 2 * kDp : 0.0, 1e-6) << x << ", " << y;
      two_layers += in;
      eroded_volume += e * b.cell_area();
    }
  EXPECT_EQ(two_layers, 200);
  EXPECT_NEAR(eroded_volume, 400 * kV, 1e-6);
  std::ifstream csv(run.tmp.path / "out/volumes.csv");
  std::string header, row0, row1;
  std::getline(csv, header);
  std::getline(csv, row0);
  std::getline(csv, row1);
  EXPECT_EQ(header,
            "time_s,fluid_m3,source_m3,entrained_m3,bed_failure_m3,bed_held_m3,moving_m3,deposited_m3,left_m3,inflow_m3,fluid_debris_m3,fluid_bed_m3,"
            "left_debris_m3,left_bed_m3");
  EXPECT_EQ(row1.substr(0, 2), "1,");
  std::ifstream h5(run.tmp.path / "out/volumes.h5", std::ios::binary);
  char sig[4] = {};
  h5.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "HDF");
  for (const auto& e : fs::directory_iterator(run.tmp.path / "out"))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

// Bed failure apart from entrainment (issue 33): half the eroded bed (the 200 particles that
// started at y < 1) left by bed failure. volumes.csv splits the 400 into 200 entrained and 200 bed
// failure (source unchanged), and the two depth rasters hold 2 dp each on their own half of the
// eroded area, 0 on the other, each integrating to its 0.025 m3.
TEST(Volumes, BedFailureIsReportedApartFromEntrainment) {
  const ErodedRun run(true);
  const Table t = volume_series(run.dir.string(), {});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_NEAR(t.rows[1][2], 800 * kV, 1e-12);  // source
  EXPECT_NEAR(t.rows[1][3], 200 * kV, 1e-12);  // entrained
  EXPECT_NEAR(t.rows[1][4], 200 * kV, 1e-12);  // bed failure
  ExportOptions o;
  o.what = {"erosion-depth,bed-failure-depth"};
  o.out_dir = (run.tmp.path / "out").string();
  const ExportResult r = export_run(run.dir.string(), o);
  ASSERT_EQ(r.files.size(), 2u);
  for (const bool failure : {false, true}) {
    const fs::path f = run.tmp.path / "out" / (failure ? "bed_failure_depth.tif" : "erosion_depth.tif");
    const Band b = read_band(f);
    double volume = 0;
    for (int row = 0; row < b.ny; ++row)
      for (int c = 0; c < b.nx; ++c) {
        const double x = b.x(c), y = b.y(row);
        const float e = b.v[size_t(row) * b.nx + c];
        const bool eroded = x > 1.0 && x < 1.5 && y > 0.5 && y < 1.5;
        const bool mine = eroded && ((y < 1.0) == failure);
        EXPECT_NEAR(e, mine ? 2 * kDp : 0.0, 1e-6) << f << " " << x << ", " << y;
        volume += e * b.cell_area();
      }
    EXPECT_NEAR(volume, 200 * kV, 1e-6) << f;
  }
}

// Outflow: 40 source particles and 100 of the entrained bed particles left the run before the last
// snapshot (the solver lists them in outflow.csv). The volumes count them per material; the
// erosion depth still shows the whole 400 particles' lowering.
TEST(Volumes, OutflowIsCountedPerMaterialAndInTheErosionDepth) {
  const ErodedRun run;
  const std::string last_file = (run.dir / "snapshots/snap_0001.h5").string();
  SnapshotMeta m;
  const ParticleSet full = read_snapshot(last_file, &m);
  ParticleSet kept;
  std::ofstream csv(run.dir / "outflow.csv");
  csv << "time_s,id,material,kind,release,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,reason,volume_m3,mass_kg\n";
  size_t source_gone = 0, bed_gone = 0;
  for (size_t i = 0; i < full.size(); ++i) {
    const bool fluid = full.kind[i] == uint8_t(Kind::fluid);
    const bool gone = fluid && ((full.material[i] == 0 && source_gone < 40) || (full.material[i] == 1 && full.pos[i].y > 1.25));
    if (!gone) {
      kept.pos.push_back(full.pos[i]);
      kept.vel.push_back(full.vel[i]);
      kept.rho.push_back(full.rho[i]);
      kept.id.push_back(full.id[i]);
      kept.kind.push_back(full.kind[i]);
      kept.group.push_back(full.group[i]);
      kept.material.push_back(full.material[i]);
      continue;
    }
    (full.material[i] == 0 ? source_gone : bed_gone) += 1;
    csv << "0.5," << full.id[i] << ',' << (full.material[i] == 0 ? "debris,fluid,none" : "bed,fluid,entrained")
        << ",0,0,0,0,0,0,xmax," << kV << ",0\n";
  }
  csv.close();
  ASSERT_EQ(source_gone, 40u);
  ASSERT_EQ(bed_gone, 100u);
  write_snapshot(last_file, kept, m);
  const Table t = volume_series(run.dir.string(), {});
  const auto at = [&](const char* name) {
    const size_t c = size_t(std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin());
    EXPECT_LT(c, t.columns.size()) << name;
    return t.rows.back()[c];
  };
  EXPECT_NEAR(at("left_m3"), 140 * kV, 1e-12);
  EXPECT_NEAR(at("left_debris_m3"), 40 * kV, 1e-12);
  EXPECT_NEAR(at("left_bed_m3"), 100 * kV, 1e-12);
  EXPECT_NEAR(at("entrained_m3"), 300 * kV, 1e-12);  // what is still in the run
  // The balance per material: the first snapshot's = what remains + what left.
  EXPECT_NEAR(at("source_m3") + at("left_debris_m3"), 800 * kV, 1e-12);
  EXPECT_NEAR(at("entrained_m3") + at("bed_held_m3") + at("left_bed_m3"), 1600 * kV, 1e-12);
  ExportOptions o;
  o.what = {"erosion-depth"};
  o.out_dir = (run.tmp.path / "out").string();
  export_run(run.dir.string(), o);
  const Band b = read_band(run.tmp.path / "out/erosion_depth.tif");
  double volume = 0;
  for (int row = 0; row < b.ny; ++row)
    for (int c = 0; c < b.nx; ++c) {
      const bool eroded = b.x(c) > 1.0 && b.x(c) < 1.5 && b.y(row) > 0.5 && b.y(row) < 1.5;
      EXPECT_NEAR(b.v[size_t(row) * b.nx + c], eroded ? 2 * kDp : 0.0, 1e-6) << b.x(c) << ", " << b.y(row);
      volume += b.v[size_t(row) * b.nx + c] * b.cell_area();
    }
  EXPECT_NEAR(volume, 400 * kV, 1e-6);
}

}  // namespace
}  // namespace sekiryu::post
