// `sekiryu export RUN`: hazard rasters (COG) and the run-out extent (GeoPackage, GeoJSON)
// from a run's snapshots. A thin layer over post::export_run (docs/products.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "sekiryu/post/export.h"

namespace sekiryu::app {

std::function<int()> add_export(CLI::App& app) {
  struct Args {
    std::string run, what, out, crs, method = "column";
    std::vector<int> level_sets;
    double cell = 0;
    std::optional<double> threshold;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  std::string names;
  for (const auto& p : post::products()) names += (names.empty() ? "" : ",") + std::string(p.name);
  auto* cmd = app.add_subcommand("export", "Hazard rasters (Cloud-Optimised GeoTIFF) and run-out extent "
                                           "(GeoPackage, GeoJSON) from a run's snapshots");
  cmd->add_option("run", a->run, "Run folder (holding snapshots/snap_NNNN.h5)")->required();
  cmd->add_option("--what", a->what, "Products, comma-separated (default: all): " + names);
  cmd->add_option("--out", a->out, "Output folder (default: RUN/products)");
  cmd->add_option("--cell", a->cell, "Cell size in m (default: the scene's georef grid, else dp)");
  cmd->add_option("--threshold", a->threshold,
                  "Smoothed flow depth in m above which a cell counts as flow (arrival, extent, maxima); default: "
                  "automatic, 0.1 m or two particles' worth of smoothed depth where that is more");
  cmd->add_option("--crs", a->crs, "CRS of the products (WKT or EPSG:NNNN), replacing the scene's; assigned, not reprojected");
  cmd->add_option("--depth-method", a->method, "Flow depth from particles: column or surface (docs/products.md)")
      ->capture_default_str();
  cmd->add_option("--level-sets", a->level_sets, "Snapshot numbers for the OpenVDB level sets (default: the last)")
      ->delimiter(',');
  cmd->add_flag("--quiet,-q", a->quiet, "Only warnings and errors");
  return [a] {
    post::ExportOptions o;
    o.what = {a->what};
    o.out_dir = a->out;
    o.cell = a->cell;
    o.threshold = a->threshold;
    o.crs = a->crs;
    o.method = post::depth_method_from_name(a->method);
    o.level_sets = a->level_sets;
    if (!a->quiet) o.log = [](const std::string& s) { std::printf("%s\n", s.c_str()); };
    o.warning = [](const std::string& s) { std::fprintf(stderr, "sekiryu export: warning: %s\n", s.c_str()); };
    const post::ExportResult r = post::export_run(a->run, o);
    if (!a->quiet) {
      std::printf("%d snapshots -> %zu files:\n", r.snapshots, r.files.size());
      for (const auto& f : r.files) std::printf("  %s\n", f.c_str());
      if (r.extent_area > 0) std::printf("extent: %.6g m2, perimeter %.6g m\n", r.extent_area, r.extent_perimeter);
      if (r.runout && r.runout->released) {
        const auto& ro = *r.runout;
        std::printf("run-out: reach %.4g m (drop %.4g m, travel angle %.3g deg)", ro.reach_length, ro.reach_drop,
                    ro.reach_angle_deg);
        if (ro.stopped_anywhere)
          std::printf("; last snapshot: toe %.4g m (%.3g deg), %.4g m2, up to %.3g m deep, centre moved %.4g m",
                      ro.stop_length, ro.stop_angle_deg, ro.stop_area, ro.stop_max_depth, ro.centre_travel);
        std::printf("\n");
      }
    }
    return 0;
  };
}

}  // namespace sekiryu::app
