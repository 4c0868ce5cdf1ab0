// `sekiryu prepare`: DTM + polygons -> scene folder (scene.yaml, particles.h5, summary.json),
// or the generated USGS flume (--usgs-flume). A thin layer over terrain::prepare and
// terrain::prepare_usgs_flume; errors are InputError (exit 2, see main.cpp).
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "commands.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/terrain/flume.h"
#include "sekiryu/terrain/prepare.h"

namespace sekiryu::app {

std::function<int()> add_prepare(CLI::App& app) {
  auto o = std::make_shared<terrain::PrepareOptions>();
  auto fl = std::make_shared<terrain::FlumeOptions>();
  auto flume = std::make_shared<bool>(false);
  struct Opt {
    double depth = 0, bed_depth = 0, dam_height = 0, dam_thickness = 0, building_height = 0, clearance = 0, reproject = 0;
    std::vector<double> diameter, axes;
  };
  auto v = std::make_shared<Opt>();
  auto* c = app.add_subcommand("prepare", "Build a scene from a DTM (GeoTIFF or any GDAL raster) and polygons, or the USGS flume");
  c->add_flag("--usgs-flume", *flume,
              "Generate the USGS debris-flow flume (95 m at 31 deg, bed x = 6..53 m, 6 m3 behind a headgate) instead of "
              "reading a DTM; takes --dp, --materials, --source-material, --bed-material, --bed-depth, --gate-speed, "
              "--no-bed, --t-end, --output-every, --zeta, --name, --force, --out");
  c->add_option("--dtm", o->dtm, "Terrain raster in a projected CRS (metres); band 1, nodata respected");
  c->add_option("--source", o->sources, "Source polygons (GeoJSON, GeoPackage, Shapefile); attributes depth (m) or volume (m3), material");
  c->add_option("--area", o->area, "Computation-area polygon (default: the DTM's valid extent)");
  c->add_option("--dp", o->dp, "Particle spacing (m)")->required();
  auto* dopt = c->add_option("--depth", v->depth, "Source depth (m) for polygons without depth/volume attributes");
  c->add_option("--layers", o->layers, "Terrain boundary layers under the surface (also wall and roof layers of buildings)")
      ->capture_default_str();
  c->add_option("--crs", o->crs, "CRS of a raster that has none (EPSG:n, WKT, PROJ)");
  auto* rpopt = c->add_option("--reproject-resolution", v->reproject,
                              "Reproject a geographic DTM (degrees) to the UTM zone of its centre at this cell size (m)");
  c->add_option("--materials", o->materials, "YAML file with a `materials:` list in the scene format, copied into scene.yaml");
  c->add_option("--source-material", o->source_material, "Material of sources without a `material` attribute (default: the first non-erodible)");
  c->add_option("--erosion", o->erosion, "Erosion-zone polygons: bed particles from the surface down to bed_depth; attributes bed_depth (m), material");
  auto* bdopt = c->add_option("--bed-depth", v->bed_depth, "Bed depth (m) for zones without a bed_depth attribute");
  c->add_option("--bed-depth-raster", o->bed_depth_raster, "Raster of bed depth (m), in the DTM's CRS, for zones without a bed_depth attribute");
  c->add_option("--bed-material", o->bed_material, "Material of zones without a `material` attribute (default: the first erodible)");
  c->add_option("--check-dam", o->check_dams, "Check-dam axes (lines); attributes height (crest above the lowest ground under it, m) or crest_z, thickness (m)");
  auto* dhopt = c->add_option("--dam-height", v->dam_height, "Crest height (m) of dams without a height/crest_z attribute");
  auto* dtopt = c->add_option("--dam-thickness", v->dam_thickness, "Thickness (m) of dams without a thickness attribute");
  c->add_option("--building", o->buildings, "Building footprints (polygons); attribute height (m above ground)");
  auto* bhopt = c->add_option("--building-height", v->building_height, "Height (m) of buildings without a height attribute");
  c->add_option("--boulders", o->boulders, "Boulder positions (points); attributes mesh (OBJ/STL/PLY), scale, yaw, pitch, roll (deg), z, density");
  c->add_option("--boulder-mesh", o->boulder_mesh, "Mesh (OBJ/STL/PLY, closed) for boulder points without a mesh attribute");
  c->add_option("--boulders-scatter", o->boulder_scatter,
                "Polygons to scatter boulders in (non-overlapping, resting on the terrain); attribute count, else --scatter-count");
  c->add_option("--scatter-count", o->scatter_count, "Boulders per scatter polygon without a count attribute");
  c->add_option("--scatter-diameter", v->diameter, "Boulder diameters MIN MAX (m; the bounding sphere's)")->expected(2);
  c->add_option("--scatter-distribution", o->scatter_distribution, "Diameter distribution: uniform or lognormal (truncated to MIN MAX)")
      ->capture_default_str();
  c->add_option("--scatter-median", o->scatter_median, "lognormal: median diameter (m; default sqrt(MIN MAX))");
  c->add_option("--scatter-sigma", o->scatter_sigma, "lognormal: standard deviation of ln d")->capture_default_str();
  c->add_option("--scatter-seed", o->scatter_seed, "Random seed (the same seed gives the same boulders)")->capture_default_str();
  c->add_option("--scatter-axes", v->axes, "Ellipsoid semi-axes A B C in proportion (default 1 1 1: spheres)")->expected(3);
  c->add_option("--scatter-mesh", o->scatter_mesh, "Closed mesh (OBJ/STL/PLY) scaled to each diameter instead of an ellipsoid");
  auto* clopt = c->add_option("--scatter-clearance", v->clearance,
                              "Least horizontal gap (m) between scattered boulders and to sources, dams, buildings (default dp)");
  c->add_option("--scatter-density", o->scatter_density, "Density of scattered boulders (kg/m3)")->capture_default_str();
  c->add_option("--t-end", o->t_end, "Simulated end time written to the scene (s)")->capture_default_str();
  c->add_option("--output-every", o->output_every, "Snapshot interval written to the scene (s)")->capture_default_str();
  c->add_option("--zeta", o->zeta, "Coefficient of sound: c0 = zeta sqrt(g H), H the deepest source + bed column")->capture_default_str();
  c->add_option("--gate-speed", fl->gate_speed, "--usgs-flume: headgate opening speed (m/s)")->capture_default_str();
  c->add_flag("--no-bed", fl->no_bed, "--usgs-flume: a bare (non-erodible) bed, as USGS tests I and J");
  c->add_option("--name", o->name, "Scene name (default: the output folder's name)");
  c->add_option("--max-particles", o->max_particles, "Refuse a dp that needs more particles than this")->capture_default_str();
  c->add_flag("--force", o->overwrite, "Replace an existing output folder");
  c->add_option("--out", o->out, "Output folder")->required();
  return [=] {
    if (*flume) {
      if (!o->dtm.empty() || !o->sources.empty() || !o->erosion.empty())
        throw InputError("--usgs-flume builds its own terrain, source and bed; leave out --dtm, --source and --erosion");
      fl->dp = o->dp;
      fl->materials = o->materials;
      fl->source_material = o->source_material;
      fl->bed_material = o->bed_material;
      if (bdopt->count() > 0) fl->bed_depth = v->bed_depth;
      fl->t_end = o->t_end;
      fl->output_every = o->output_every;
      fl->zeta = o->zeta;
      fl->name = o->name;
      fl->max_particles = o->max_particles;
      fl->overwrite = o->overwrite;
      fl->out = o->out;
      const terrain::PrepareResult r = terrain::prepare_usgs_flume(*fl);
      std::fputs(r.summary_json.c_str(), stdout);
      std::fprintf(stderr, "prepared the USGS flume: %zu fixed + %zu moving boundary, %zu bed (%.6g m3), %zu fluid (%.6g m3) -> %s\n",
                   r.boundary, r.moving, r.bed, r.bed_volume, r.fluid, r.source_volume, r.scene_file.c_str());
      return 0;
    }
    if (o->dtm.empty()) throw InputError("--dtm: a raster is required (or --usgs-flume)");
    if (o->sources.empty()) throw InputError("--source: at least one source polygon file is required");
    if (dopt->count() > 0) o->depth = v->depth;
    if (bdopt->count() > 0) o->bed_depth = v->bed_depth;
    if (dhopt->count() > 0) o->dam_height = v->dam_height;
    if (dtopt->count() > 0) o->dam_thickness = v->dam_thickness;
    if (bhopt->count() > 0) o->building_height = v->building_height;
    if (v->diameter.size() == 2) {
      o->scatter_d_min = v->diameter[0];
      o->scatter_d_max = v->diameter[1];
    }
    if (v->axes.size() == 3) o->scatter_axes = {v->axes[0], v->axes[1], v->axes[2]};
    if (clopt->count() > 0) o->scatter_clearance = v->clearance;
    if (rpopt->count() > 0) o->reproject_resolution = v->reproject;
    const terrain::PrepareResult r = terrain::prepare(*o);
    std::fputs(r.summary_json.c_str(), stdout);
    std::fprintf(stderr,
                 "prepared %zu boundary (%zu of dams and buildings, %zu of boulders) + %zu bed (%.6g m3) + %zu fluid "
                 "particles (%.6g m3 of source) -> %s\n",
                 r.boundary, r.structure, r.boulder, r.bed, r.bed_volume, r.fluid, r.source_volume, r.scene_file.c_str());
    for (const std::string& w : r.warnings) std::fprintf(stderr, "sekiryu prepare: warning: %s\n", w.c_str());
    return 0;
  };
}

}  // namespace sekiryu::app
