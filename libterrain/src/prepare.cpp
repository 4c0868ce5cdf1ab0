// terrain::prepare: load, generate, and write scene.yaml + particles.h5 + summary.json into a
// temporary folder beside the output, renamed into place only when everything is written.
#include "sekiryu/terrain/prepare.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "rheology/yield.h"
#include "scene_writer.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/generate.h"
#include "sekiryu/terrain/mesh.h"
#include "sekiryu/terrain/polygons.h"
#include "sekiryu/terrain/scatter.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace fs = std::filesystem;
namespace {

using detail::shortest;
constexpr double kG = 9.81, kRho0 = 1000, kGamma = 7;
constexpr double kBytesPerParticle = 150;

using detail::cat;

void positive(const std::optional<double>& v, const char* option) {
  if (v && !(*v > 0) ) throw InputError(cat(option, " = ", shortest(*v), " m: must be > 0"));
}

// A feature's numeric attribute, else the option; a non-numeric attribute is an error.
template <class F>
std::optional<double> number(const F& f, const std::string& key, const std::optional<double>& fallback) {
  if (const auto it = f.numbers.find(key); it != f.numbers.end()) return it->second;
  if (const auto it = f.texts.find(key); it != f.texts.end())
    throw InputError(cat(f.label(), ": attribute `", key, "` = '", it->second, "' is not a number"));
  return fallback;
}

// The material of a feature: attribute `material`, else the option, else `dflt` (-1: none).
template <class F>
int material_of(const F& f, const detail::MaterialsFile* mats, const std::string& option, const char* option_name,
                int dflt, const char* what) {
  std::string name;
  std::string who = f.label();
  if (const auto it = f.texts.find("material"); it != f.texts.end()) name = it->second;
  else if (!option.empty()) { name = option; who = cat(option_name, " (for ", f.label(), ")"); }
  if (!mats) {
    if (!name.empty())
      throw InputError(cat(who, ": material '", name, "' given but no materials are defined; pass --materials FILE"));
    return 0;
  }
  if (name.empty()) {
    if (dflt < 0)
      throw InputError(cat(f.label(), ": no ", what, " material: give the attribute `material` or ", option_name,
                           " (defined: ", mats->names(), ")"));
    return dflt;
  }
  return mats->index(name, who);
}

std::vector<Source> read_sources(const PrepareOptions& o, const std::string& crs_wkt, const detail::MaterialsFile* mats) {
  positive(o.depth, "--depth");
  int dflt = -1;
  if (mats)
    for (size_t k = 0; k < mats->materials.size() && dflt < 0; ++k)
      if (!mats->materials[k].erodible) dflt = int(k);
  std::vector<Source> out;
  for (const std::string& file : o.sources)
    for (Polygon& p : read_polygons(file, crs_wkt)) {
      Source s;
      const auto d = p.numbers.find("depth"), v = p.numbers.find("volume");
      if (d != p.numbers.end() && v != p.numbers.end())
        throw InputError(p.label() + ": has both `depth` and `volume`; give one");
      if (v != p.numbers.end()) s.volume = v->second;
      else s.depth = number(p, "depth", o.depth);
      s.material = material_of(p, mats, o.source_material, "--source-material", dflt, "source");
      s.shape = std::move(p);
      out.push_back(std::move(s));
    }
  return out;
}

// A raster that must share the DTM's CRS (a raster without one is taken to be in it).
Dtm load_aligned_raster(const std::string& path, const Dtm& dtm, const char* option) {
  Dtm r;
  try {
    r = load_dtm(path, "");
  } catch (const InputError& e) {
    if (std::string(e.what()).find("has no CRS") == std::string::npos) throw;
    r = load_dtm(path, dtm.crs_wkt);
  }
  if (!same_crs(r.crs_wkt, dtm.crs_wkt))
    throw InputError(cat(path, " (", option, "): its CRS differs from the DTM's ", dtm.file,
                         "; reproject it, e.g. gdalwarp -t_srs ", dtm.crs_name.empty() ? "<DTM CRS>" : dtm.crs_name, " ",
                         path, " aligned.tif"));
  return r;
}

std::vector<ErosionZone> read_zones(const PrepareOptions& o, const Dtm& dtm, const Dtm* raster,
                                    const detail::MaterialsFile* mats) {
  positive(o.bed_depth, "--bed-depth");
  std::vector<ErosionZone> out;
  if (o.erosion.empty()) return out;
  if (!mats) throw InputError(cat("--erosion ", o.erosion.front(), ": erosion zones need --materials with an erodible material"));
  int dflt = -1;
  for (size_t k = 0; k < mats->materials.size() && dflt < 0; ++k)
    if (mats->materials[k].erodible) dflt = int(k);
  for (const std::string& file : o.erosion)
    for (Polygon& p : read_polygons(file, dtm.crs_wkt)) {
      ErosionZone z;
      z.depth = number(p, "bed_depth", o.bed_depth);
      if (!p.numbers.count("bed_depth") && raster) z.depth.reset();  // the raster wins over --bed-depth
      z.depth_raster = raster;
      z.material = material_of(p, mats, o.bed_material, "--bed-material", dflt, "bed");
      z.shape = std::move(p);
      out.push_back(std::move(z));
    }
  return out;
}

std::vector<Structure> read_structures(const PrepareOptions& o, const std::string& crs_wkt) {
  positive(o.dam_height, "--dam-height");
  positive(o.dam_thickness, "--dam-thickness");
  positive(o.building_height, "--building-height");
  std::vector<Structure> out;
  for (const std::string& file : o.check_dams)
    for (Polyline& l : read_polylines(file, crs_wkt)) {
      Structure s;
      s.type = Structure::Type::check_dam;
      s.crest_z = number(l, "crest_z", std::nullopt);
      const auto h = number(l, "height", o.dam_height);
      const auto t = number(l, "thickness", o.dam_thickness);
      if (!s.crest_z && !h) throw InputError(l.label() + ": no crest: give the attribute `height` (m) or `crest_z`, or --dam-height");
      if (!t) throw InputError(l.label() + ": no thickness: give the attribute `thickness` (m) or --dam-thickness");
      s.height = h.value_or(0.0);
      s.thickness = *t;
      s.axis = std::move(l);
      out.push_back(std::move(s));
    }
  for (const std::string& file : o.buildings)
    for (Polygon& p : read_polygons(file, crs_wkt)) {
      Structure s;
      s.type = Structure::Type::building;
      const auto h = number(p, "height", o.building_height);
      if (!h) throw InputError(p.label() + ": no height: give the attribute `height` (m) or --building-height");
      s.height = *h;
      s.footprint = std::move(p);
      out.push_back(std::move(s));
    }
  return out;
}

std::vector<Boulder> read_boulders(const PrepareOptions& o, const std::string& crs_wkt) {
  std::vector<Boulder> out;
  std::map<std::string, TriMesh> meshes;  // one read per file
  for (const std::string& file : o.boulders)
    for (const Point& pt : read_points(file, crs_wkt)) {
      std::string mesh = o.boulder_mesh;
      if (const auto it = pt.texts.find("mesh"); it != pt.texts.end())
        mesh = (fs::path(file).parent_path() / it->second).lexically_normal().string();
      if (mesh.empty()) throw InputError(pt.label() + ": no mesh: give the attribute `mesh` (OBJ/STL/PLY) or --boulder-mesh");
      if (!meshes.count(mesh)) meshes.emplace(mesh, read_mesh(mesh));
      const double scale = number(pt, "scale", 1.0).value_or(1.0);
      if (!(scale > 0)) throw InputError(cat(pt.label(), ": scale = ", shortest(scale), ": must be > 0"));
      Boulder b;
      b.label = pt.label();
      b.mesh = placed(meshes.at(mesh), scale, number(pt, "yaw", 0.0).value_or(0), number(pt, "pitch", 0.0).value_or(0),
                      number(pt, "roll", 0.0).value_or(0), {pt.x, pt.y, 0.0});
      b.z = number(pt, "z", std::nullopt);
      b.density = number(pt, "density", 2650.0).value_or(2650);
      if (!(b.density > 0)) throw InputError(cat(pt.label(), ": density = ", shortest(b.density), " kg/m3: must be > 0"));
      out.push_back(std::move(b));
    }
  return out;
}

// Boulders scattered in the polygons of --boulders-scatter, clear of everything given so far.
struct ScatterRegion {
  std::string polygon;
  size_t count = 0;
  uint64_t seed = 0;
};

std::vector<Boulder> scatter_all(const PrepareOptions& o, const Dtm& dtm, const Polygon* area, const std::vector<Source>& sources,
                                 const std::vector<Structure>& structures, const std::vector<Boulder>& points,
                                 std::vector<ScatterRegion>& regions) {
  std::vector<Boulder> all;
  if (o.boulder_scatter.empty()) return all;
  ScatterSpec spec;
  if (o.scatter_distribution == "uniform") spec.distribution = ScatterSpec::Distribution::uniform;
  else if (o.scatter_distribution == "lognormal") spec.distribution = ScatterSpec::Distribution::lognormal;
  else throw InputError(cat("--scatter-distribution ", o.scatter_distribution, ": unknown (uniform, lognormal)"));
  if (!o.scatter_d_min || !o.scatter_d_max)
    throw InputError("--boulders-scatter: give the diameters with --scatter-diameter MIN MAX (m)");
  if (*o.scatter_d_min < std::sqrt(3.0) * o.dp)
    throw InputError(cat("--scatter-diameter ", shortest(*o.scatter_d_min), " m: below sqrt(3) dp = ",
                         shortest(std::sqrt(3.0) * o.dp), " m a boulder may hold no lattice point; raise the minimum or lower --dp"));
  spec.d_min = *o.scatter_d_min;
  spec.d_max = *o.scatter_d_max;
  spec.median = o.scatter_median;
  spec.sigma = o.scatter_sigma;
  spec.axes = o.scatter_axes;
  spec.clearance = o.scatter_clearance.value_or(o.dp);
  spec.density = o.scatter_density;
  std::optional<TriMesh> shape;
  if (!o.scatter_mesh.empty()) {
    shape = read_mesh(o.scatter_mesh);
    spec.shape = &*shape;
  }
  std::vector<Boulder> clear_of = points;
  uint64_t index = 0;
  for (const std::string& file : o.boulder_scatter)
    for (const Polygon& p : read_polygons(file, dtm.crs_wkt)) {
      const auto n = number(p, "count", double(o.scatter_count));
      if (!n || !(*n >= 1) || *n != std::floor(*n))
        throw InputError(cat(p.label(), ": boulder count ", shortest(n.value_or(0)),
                             ": give a whole number >= 1 (attribute `count` or --scatter-count)"));
      spec.count = size_t(*n);
      spec.seed = o.scatter_seed + index++;
      std::vector<Boulder> b = scatter_boulders(dtm, p, area, spec, o.dp, sources, structures, clear_of);
      regions.push_back({p.label(), spec.count, spec.seed});
      clear_of.insert(clear_of.end(), b.begin(), b.end());
      all.insert(all.end(), std::make_move_iterator(b.begin()), std::make_move_iterator(b.end()));
    }
  return all;
}

nlohmann::json summary(const PrepareOptions& o, const Dtm& dtm, const Model& m, const GenerateOptions& g,
                       const std::vector<ScatterRegion>& regions, double seconds) {
  using nlohmann::json;
  json s;
  s["dtm"] = dtm.file;
  if (!dtm.reprojected_from.empty())
    s["dtm_reprojected"] = {{"from", dtm.reprojected_from}, {"to", dtm.crs_name}, {"resolution_m", dtm.geotransform[1]}};
  s["dp"] = o.dp;
  s["layers"] = m.layers;
  s["max_layers"] = m.max_layers;
  s["steepest_slope_deg"] = m.steepest_slope_deg;
  s["crs"] = dtm.crs_name.empty() ? dtm.crs_wkt : dtm.crs_name;
  s["crs_wkt"] = dtm.crs_wkt;
  s["geotransform"] = dtm.geotransform;
  s["pixel_is_point"] = dtm.pixel_is_point;
  const size_t total = m.particles.size();
  s["counts"] = {{"boundary_fixed", m.boundary}, {"boundary_moving", m.moving}, {"fluid", m.fluid}, {"bed", m.bed},
                 {"total", total}, {"structures", m.structure}};
  // Counts by material (boundaries carry material 0 but are no material's mass).
  json bym = json::array();
  const size_t nmat = std::max<size_t>(1, g.materials.size());
  std::vector<size_t> nf(nmat, 0), nb(nmat, 0);
  for (size_t i = 0; i < total; ++i) {
    if (m.particles.kind[i] == uint8_t(Kind::fluid)) ++nf[m.particles.material[i]];
    if (m.particles.kind[i] == uint8_t(Kind::bed)) ++nb[m.particles.material[i]];
  }
  const double dp3 = o.dp * o.dp * o.dp;
  for (size_t k = 0; k < nmat; ++k)
    bym.push_back({{"material", g.materials.empty() ? std::string("(default)") : g.materials[k].name},
                   {"index", k},
                   {"rho0", g.materials.empty() ? g.rho0 : g.materials[k].rho0},
                   {"fluid", nf[k]}, {"bed", nb[k]},
                   {"volume_m3", double(nf[k] + nb[k]) * dp3}});
  s["counts_by_material"] = bym;
  double vol = 0;
  json src = json::array();
  for (const SourceReport& r : m.sources) {
    vol += r.volume;
    src.push_back({{"polygon", r.label}, {"material", r.material}, {"polygon_area_m2", r.polygon_area},
                   {"target_volume_m3", r.target_volume}, {"volume_m3", r.volume}, {"particles", r.particles},
                   {"columns", r.columns}, {"mean_depth_m", r.mean_depth}, {"max_depth_m", r.max_depth}});
  }
  s["sources"] = src;
  s["source_volume_m3"] = vol;
  double bvol = 0;
  json beds = json::array();
  for (const BedReport& r : m.beds) {
    bvol += r.volume;
    beds.push_back({{"polygon", r.label}, {"material", r.material}, {"polygon_area_m2", r.polygon_area},
                    {"mean_depth_m", r.mean_depth}, {"target_volume_m3", r.target_volume}, {"volume_m3", r.volume},
                    {"particles", r.particles}, {"columns", r.columns}, {"structure_columns", r.structure_columns},
                    {"max_depth_m", r.max_depth}, {"unstable_area_m2", r.unstable_area},
                    {"max_slope_deg", r.max_slope_deg},
                    // null: no bed column can fail (flat, or nothing held)
                    {"min_factor_of_safety", std::isfinite(r.min_safety) ? json(r.min_safety) : json(nullptr)}});
  }
  s["erosion_zones"] = beds;
  s["warnings"] = m.warnings;
  s["bed_volume_m3"] = bvol;
  json st = json::array();
  for (const StructureReport& r : m.structures) {
    json e = {{"feature", r.label}, {"type", r.type}, {"columns", r.columns}, {"particles", r.particles},
              {"height_m", r.height}, {"top_z_m", r.top_z}};
    if (r.type == "check_dam") {
      e["crest_z_m"] = r.crest_z;
      e["effective_thickness_m"] = r.effective_thickness;
    }
    st.push_back(e);
  }
  s["structures"] = st;
  json bo = json::array();
  for (const BoulderReport& r : m.boulders) {
    json e = {{"feature", r.label}, {"mesh", r.mesh}, {"particles", r.particles}, {"first_id", r.first},
              {"mesh_volume_m3", r.mesh_volume}, {"particle_volume_m3", r.particle_volume}, {"mass_kg", r.mass},
              {"centre_m", r.centre}, {"inertia_kg_m2", r.inertia}};
    if (r.diameter > 0) e["diameter_m"] = r.diameter;
    bo.push_back(e);
  }
  s["boulders"] = bo;
  if (!regions.empty()) {
    json sc = json::array();
    for (const ScatterRegion& r : regions) sc.push_back({{"polygon", r.polygon}, {"count", r.count}, {"seed", r.seed}});
    s["boulder_scatter"] = {{"regions", sc}, {"distribution", o.scatter_distribution},
                            {"diameter_min_m", o.scatter_d_min.value_or(0)}, {"diameter_max_m", o.scatter_d_max.value_or(0)},
                            {"clearance_m", o.scatter_clearance.value_or(o.dp)}, {"density_kg_m3", o.scatter_density},
                            {"shape", o.scatter_mesh.empty() ? std::string("ellipsoid") : o.scatter_mesh}};
  }
  s["counts"]["boulders"] = m.boulder;
  s["bbox"] = {{"min", {m.xmin, m.ymin, m.terrain_zmin}}, {"max", {m.xmax, m.ymax, std::max(m.terrain_zmax, m.fluid_zmax)}}};
  s["c0_m_per_s"] = m.c0;
  s["memory_estimate_bytes"] = double(total) * kBytesPerParticle;
  s["memory_estimate_note"] = "about 150 bytes per particle (host + device buffers of the solver)";
  s["prepare_seconds"] = seconds;
  return s;
}

}  // namespace

PrepareResult prepare(const PrepareOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out.empty()) throw InputError("--out: an output folder is required");
  if (o.dtm.empty()) throw InputError("--dtm: a raster is required");
  if (o.sources.empty()) throw InputError("--source: at least one source polygon file is required");
  if (!(o.dp > 0) || !std::isfinite(o.dp)) throw InputError(cat("--dp = ", shortest(o.dp), " m: must be > 0"));
  if (!(o.t_end > 0)) throw InputError(cat("--t-end = ", shortest(o.t_end), " s: must be > 0"));
  if (!(o.output_every >= 0)) throw InputError(cat("--output-every = ", shortest(o.output_every), " s: must be >= 0"));
  if (!(o.zeta > 0)) throw InputError(cat("--zeta = ", shortest(o.zeta), ": must be > 0"));
  const fs::path out = fs::absolute(o.out).lexically_normal();
  if (fs::exists(out) && !o.overwrite)
    throw InputError(out.string() + ": the output folder exists; remove it or pass --force");
  if (o.materials.empty() && (!o.source_material.empty() || !o.bed_material.empty()))
    throw InputError(cat(!o.source_material.empty() ? "--source-material " + o.source_material : "--bed-material " + o.bed_material,
                         ": no materials are defined; pass --materials FILE"));

  std::optional<detail::MaterialsFile> mats;
  if (!o.materials.empty()) mats = detail::read_materials_file(o.materials);
  const detail::MaterialsFile* mp = mats ? &*mats : nullptr;
  if (mp && !o.source_material.empty()) mp->index(o.source_material, "--source-material");
  if (mp && !o.bed_material.empty()) {
    const int k = mp->index(o.bed_material, "--bed-material");
    if (!mp->materials[size_t(k)].erodible)
      throw InputError(cat("--bed-material ", o.bed_material, ": not erodible in ", mp->path, "; a bed needs erodible: true"));
  }

  if (o.reproject_resolution && !(*o.reproject_resolution > 0 && std::isfinite(*o.reproject_resolution)))
    throw InputError(cat("--reproject-resolution = ", shortest(*o.reproject_resolution), " m: must be > 0"));
  const Dtm dtm = load_dtm(o.dtm, o.crs, o.reproject_resolution.value_or(0.0));
  std::optional<Polygon> area;
  if (!o.area.empty()) {
    auto polys = read_polygons(o.area, dtm.crs_wkt);
    if (polys.size() != 1)
      throw InputError(o.area + ": the computation area must be one polygon feature (a multipolygon is fine); it holds " +
                       std::to_string(polys.size()));
    area = std::move(polys.front());
  }
  const std::vector<Source> sources = read_sources(o, dtm.crs_wkt, mp);
  std::optional<Dtm> bed_raster;
  if (!o.bed_depth_raster.empty()) bed_raster = load_aligned_raster(o.bed_depth_raster, dtm, "--bed-depth-raster");
  const std::vector<ErosionZone> zones = read_zones(o, dtm, bed_raster ? &*bed_raster : nullptr, mp);
  const std::vector<Structure> structures = read_structures(o, dtm.crs_wkt);
  std::vector<Boulder> boulders = read_boulders(o, dtm.crs_wkt);
  std::vector<ScatterRegion> regions;
  {
    std::vector<Boulder> scattered = scatter_all(o, dtm, area ? &*area : nullptr, sources, structures, boulders, regions);
    boulders.insert(boulders.end(), std::make_move_iterator(scattered.begin()), std::make_move_iterator(scattered.end()));
  }

  GenerateOptions g;
  g.dp = o.dp;
  g.layers = o.layers;
  g.gamma = kGamma; g.g = kG; g.zeta = o.zeta;
  g.max_particles = o.max_particles;
  g.bytes_per_particle = kBytesPerParticle;
  if (mp)
    for (const Material& mt : mp->materials) {
      MaterialInfo info;
      info.name = mt.name;
      info.rho0 = mt.rho0;
      info.erodible = mt.erodible;
      const rheo::YieldCriterion y = rheo::yield_criterion(mt, 3);  // prepared scenes are 3-D
      info.yield_a = y.a;
      info.yield_k = y.k;
      info.p_eff = y.p_eff;
      info.strength = mt.yield == YieldKind::constant
                          ? cat("yield stress ", detail::num(mt.tau_y), " Pa")
                          : cat(mt.yield == YieldKind::mohr_coulomb ? "Mohr-Coulomb" : "Drucker-Prager", " phi ",
                                detail::num(mt.phi), " deg, cohesion ", detail::num(mt.cohesion), " Pa");
      if (mt.saturated) info.strength += ", saturated";
      g.materials.push_back(info);
      // An elastoplastic material's yield reads the walls' pressure, which only extrapolated walls
      // give (docs/rheology.md); they do not stiffen as a particle closes in, so the terrain must
      // be as thick as the kernel's reach normal to its local slope: 3 dp (ceil(2h/dp) - 1 at
      // h = sqrt(3) dp), as a box wall. With 3 layers stacked vertically a settling deposit went
      // through a 30-36 degree gully at dp 0.5 m; with 5 it did not (docs/accuracy.md).
      if (mt.rheology == RheologyKind::elastoplastic) g.min_normal_layers = 4;
    }
  // Boundaries take the first source's density, so wall and flow particles weigh alike.
  g.rho0 = mp ? g.materials[size_t(sources.front().material)].rho0 : kRho0;
  const Model m = generate(dtm, area ? &*area : nullptr, sources, g, zones, structures, boulders);
  const std::string name = o.name.empty() ? out.filename().string() : o.name;

  detail::SceneText t;
  t.header = cat("Prepared by `sekiryu prepare` from ", dtm.file, " (docs/terrain.md).");
  t.name = name;
  t.dp = o.dp; t.rho0 = g.rho0; t.gamma = kGamma; t.zeta = o.zeta; t.c0 = m.c0; t.g = kG;
  t.c0_note = "zeta sqrt(g * deepest source + bed column), as used for the initial densities";
  t.t_end = o.t_end;
  t.output_every = o.output_every;
  const double dp = o.dp;
  t.domain_min = {m.xmin - dp, m.ymin - dp, m.terrain_zmin - 2 * dp};
  t.domain_max = {m.xmax + dp, m.ymax + dp, std::max(m.terrain_zmax, m.fluid_zmax) + m.max_depth + 10 * dp};
  t.domain_note = "terrain bounding box; z from below the deepest layer to above the highest mass; the flow leaves "
                  "through every face and off the terrain (outflow.csv)";
  t.outflow = true;
  t.extrapolated_walls = g.min_normal_layers > 0;
  t.crs = dtm.crs_name.empty() ? dtm.crs_wkt : dtm.crs_name;
  t.geotransform = dtm.geotransform;
  t.materials = mp;

  SnapshotMeta meta;
  meta.dp = dp;
  meta.dimension = 3;
  meta.h = std::sqrt(3.0) * dp;
  meta.rho0 = g.rho0;
  meta.mass = g.rho0 * dp * dp * dp;
  meta.scene = name;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PrepareResult r;
  r.summary_json = summary(o, dtm, m, g, regions, secs).dump(2) + "\n";
  detail::write_scene_folder(out.string(), o.overwrite, m.particles, meta, detail::scene_yaml(t), r.summary_json);
  r.scene_file = (out / "scene.yaml").string();
  r.particles_file = (out / "particles.h5").string();
  r.summary_file = (out / "summary.json").string();
  r.boundary = m.boundary;
  r.fluid = m.fluid;
  r.bed = m.bed;
  r.structure = m.structure;
  r.boulder = m.boulder;
  for (const SourceReport& s : m.sources) r.source_volume += s.volume;
  for (const BedReport& s : m.beds) r.bed_volume += s.volume;
  r.warnings = m.warnings;
  return r;
}

}  // namespace sekiryu::terrain
