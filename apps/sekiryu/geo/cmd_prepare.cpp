// `sekiryu prepare`: DTM + polygons -> scene folder (scene.yaml, particles.h5, summary.json).
// A thin layer over terrain::prepare; errors are InputError (exit 2, see main.cpp).
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.h"
#include "sekiryu/terrain/prepare.h"

namespace sekiryu::app {

std::function<int()> add_prepare(CLI::App& app) {
  auto o = std::make_shared<terrain::PrepareOptions>();
  auto depth = std::make_shared<double>(0.0);
  auto* c = app.add_subcommand("prepare", "Build a scene from a DTM (GeoTIFF or any GDAL raster) and source polygons");
  c->add_option("--dtm", o->dtm, "Terrain raster in a projected CRS (metres); band 1, nodata respected")->required();
  c->add_option("--source", o->sources, "Source polygons (GeoJSON, GeoPackage, Shapefile); attribute depth (m) or volume (m3)")
      ->required();
  c->add_option("--area", o->area, "Computation-area polygon (default: the DTM's valid extent)");
  c->add_option("--dp", o->dp, "Particle spacing (m)")->required();
  auto* dopt = c->add_option("--depth", *depth, "Source depth (m) for polygons without depth/volume attributes");
  c->add_option("--layers", o->layers, "Terrain boundary layers under the surface")->capture_default_str();
  c->add_option("--crs", o->crs, "CRS of a raster that has none (EPSG:n, WKT, PROJ)");
  c->add_option("--t-end", o->t_end, "Simulated end time written to the scene (s)")->capture_default_str();
  c->add_option("--output-every", o->output_every, "Snapshot interval written to the scene (s)")->capture_default_str();
  c->add_option("--name", o->name, "Scene name (default: the output folder's name)");
  c->add_option("--max-particles", o->max_particles, "Refuse a dp that needs more particles than this")->capture_default_str();
  c->add_flag("--force", o->overwrite, "Replace an existing output folder");
  c->add_option("--out", o->out, "Output folder")->required();
  return [o, depth, dopt] {
    if (dopt->count() > 0) o->depth = *depth;
    const terrain::PrepareResult r = terrain::prepare(*o);
    std::fputs(r.summary_json.c_str(), stdout);
    std::fprintf(stderr, "prepared %zu boundary + %zu fluid particles (%.6g m3 of source) -> %s\n", r.boundary, r.fluid,
                 r.source_volume, r.scene_file.c_str());
    return 0;
  };
}

}  // namespace sekiryu::app
