// terrain::prepare: load, generate, and write scene.yaml + particles.h5 + summary.json into a
// temporary folder beside the output, renamed into place only when everything is written.
#include "sekiryu/terrain/prepare.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/dtm.h"
#include "sekiryu/terrain/generate.h"
#include "sekiryu/terrain/polygons.h"

namespace sekiryu::terrain {
namespace fs = std::filesystem;
namespace {

constexpr double kG = 9.81, kRho0 = 1000, kGamma = 7, kZeta = 20;
constexpr double kBytesPerParticle = 150;

std::string num(double v) {  // shortest text that reads back to the same double
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

template <class... A>
std::string cat(const A&... a) {  // (g++ 12 warns falsely on "literal" + std::string temporaries)
  std::string r;
  (r += ... += a);
  return r;
}

std::string vec3(double a, double b, double c) { return cat("[", num(a), ", ", num(b), ", ", num(c), "]"); }

std::string yaml_quote(const std::string& s) {  // single-quoted YAML scalar
  std::string o;
  o.reserve(s.size() + 8);
  o.push_back('\'');
  for (char c : s) {
    o.push_back(c);
    if (c == '\'') o.push_back('\'');
  }
  o.push_back('\'');
  return o;
}

std::vector<Source> read_sources(const PrepareOptions& o, const std::string& crs_wkt) {
  if (o.depth && !(*o.depth > 0)) {
    std::ostringstream m;
    m << "--depth = " << *o.depth << " m: must be > 0";
    throw InputError(m.str());
  }
  std::vector<Source> out;
  for (const std::string& file : o.sources)
    for (Polygon& p : read_polygons(file, crs_wkt)) {
      Source s;
      const auto d = p.numbers.find("depth"), v = p.numbers.find("volume");
      if (d != p.numbers.end() && v != p.numbers.end())
        throw InputError(p.label() + ": has both `depth` and `volume`; give one");
      if (v != p.numbers.end()) s.volume = v->second;
      else if (d != p.numbers.end()) s.depth = d->second;
      else s.depth = o.depth;
      s.shape = std::move(p);
      out.push_back(std::move(s));
    }
  return out;
}

std::string scene_yaml(const PrepareOptions& o, const Dtm& dtm, const Model& m, const std::string& name) {
  const double dp = o.dp;
  const double zlo = m.terrain_zmin - 2 * dp;
  const double ztop = std::max(m.terrain_zmax, m.fluid_zmax) + m.max_depth + 10 * dp;
  const double margin = dp;  // the lattice's outer particles stay strictly inside
  std::ostringstream y;
  y << "# Prepared by `sekiryu prepare` from " << dtm.file << " (docs/terrain.md).\n"
    << "# Every physics key is written explicitly; edit freely, the particles stay valid while dp is kept.\n"
    << "name: " << yaml_quote(name) << "\n"
    << "dimension: 3\n"
    << "dp: " << num(dp) << "\n"
    << "gravity: " << vec3(0, 0, -kG) << "\n"
    << "time:\n  end: " << num(o.t_end) << "\n"
    << "kernel:\n  type: wendland\n  h_over_dp: " << num(std::sqrt(3.0)) << "\n"
    << "eos:\n  rho0: " << num(kRho0) << "\n  gamma: " << num(kGamma) << "\n  c0: " << num(m.c0)
    << "            # zeta sqrt(g * deepest source column), as used for the initial densities\n"
    << "  zeta: " << num(kZeta) << "\n  h_ref: 0\n"
    << "viscosity:\n  model: artificial\n  alpha: 0.1\n  nu: 1.0e-6\n  cs: 0.12\n  ci: 0.0066\n  boundary: true\n"
    << "density_diffusion:\n  model: fourtakas\n  delta: 0.1\n"
    << "integrator:\n  scheme: symplectic\n  verlet_ns: 40\n  cfl: 0.2\n  viscous_dt_coef: 0.125\n"
    << "  dt_fixed: 0\n  dt_min: 1.0e-9\n"
    << "neighbours:\n  cells_per_support: 2\n"
    << "domain:                # terrain bounding box; z from below the deepest layer to above the highest mass\n"
    << "  min: " << vec3(m.xmin - margin, m.ymin - margin, zlo) << "\n"
    << "  max: " << vec3(m.xmax + margin, m.ymax + margin, ztop) << "\n"
    << "  periodic: []\n"
    << "output:\n  every: " << num(o.output_every) << "\n  vtk: true\n"
    << "particles: particles.h5\n"
    << "georef:\n  crs: " << yaml_quote(dtm.crs_name.empty() ? dtm.crs_wkt : dtm.crs_name) << "\n  geotransform: [";
  for (int k = 0; k < 6; ++k) y << (k ? ", " : "") << num(dtm.geotransform[size_t(k)]);
  y << "]\n";
  return y.str();
}

nlohmann::json summary(const PrepareOptions& o, const Dtm& dtm, const Model& m, double seconds) {
  using nlohmann::json;
  json s;
  s["dtm"] = dtm.file;
  s["dp"] = o.dp;
  s["layers"] = o.layers;
  s["crs"] = dtm.crs_name.empty() ? dtm.crs_wkt : dtm.crs_name;
  s["crs_wkt"] = dtm.crs_wkt;
  s["geotransform"] = dtm.geotransform;
  s["pixel_is_point"] = dtm.pixel_is_point;
  s["counts"] = {{"boundary_fixed", m.boundary}, {"fluid", m.fluid}, {"total", m.boundary + m.fluid}};
  double vol = 0;
  json src = json::array();
  for (const SourceReport& r : m.sources) {
    vol += r.volume;
    src.push_back({{"polygon", r.label}, {"polygon_area_m2", r.polygon_area}, {"target_volume_m3", r.target_volume},
                   {"volume_m3", r.volume}, {"particles", r.particles}, {"columns", r.columns},
                   {"mean_depth_m", r.mean_depth}, {"max_depth_m", r.max_depth}});
  }
  s["sources"] = src;
  s["source_volume_m3"] = vol;
  s["bbox"] = {{"min", {m.xmin, m.ymin, m.terrain_zmin}}, {"max", {m.xmax, m.ymax, std::max(m.terrain_zmax, m.fluid_zmax)}}};
  s["c0_m_per_s"] = m.c0;
  s["memory_estimate_bytes"] = double(m.boundary + m.fluid) * kBytesPerParticle;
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
  if (!(o.dp > 0) || !std::isfinite(o.dp)) throw InputError(cat("--dp = ", num(o.dp), " m: must be > 0"));
  if (!(o.t_end > 0)) throw InputError(cat("--t-end = ", num(o.t_end), " s: must be > 0"));
  if (!(o.output_every >= 0)) throw InputError(cat("--output-every = ", num(o.output_every), " s: must be >= 0"));
  const fs::path out = fs::absolute(o.out).lexically_normal();
  if (fs::exists(out) && !o.overwrite)
    throw InputError(out.string() + ": the output folder exists; remove it or pass --force");

  const Dtm dtm = load_dtm(o.dtm, o.crs);
  std::optional<Polygon> area;
  if (!o.area.empty()) {
    auto polys = read_polygons(o.area, dtm.crs_wkt);
    if (polys.size() != 1)
      throw InputError(o.area + ": the computation area must be one polygon feature (a multipolygon is fine); it holds " +
                       std::to_string(polys.size()));
    area = std::move(polys.front());
  }
  const std::vector<Source> sources = read_sources(o, dtm.crs_wkt);
  GenerateOptions g;
  g.dp = o.dp;
  g.layers = o.layers;
  g.rho0 = kRho0; g.gamma = kGamma; g.g = kG; g.zeta = kZeta;
  g.max_particles = o.max_particles;
  g.bytes_per_particle = kBytesPerParticle;
  const Model m = generate(dtm, area ? &*area : nullptr, sources, g);
  const std::string name = o.name.empty() ? out.filename().string() : o.name;

  // Everything goes to a temporary sibling first.
  fs::create_directories(out.parent_path());
  const fs::path tmp = out.parent_path() / cat(".", out.filename().string(), ".tmp-", std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  PrepareResult r;
  try {
    SnapshotMeta meta;
    meta.dp = o.dp;
    meta.dimension = 3;
    meta.h = std::sqrt(3.0) * o.dp;
    meta.rho0 = kRho0;
    meta.mass = kRho0 * o.dp * o.dp * o.dp;
    meta.scene = name;
    meta.scene_file = (out / "scene.yaml").string();
    write_snapshot((tmp / "particles.h5").string(), m.particles, meta);
    {
      std::ofstream f(tmp / "scene.yaml");
      f << scene_yaml(o, dtm, m, name);
      if (!f) throw InputError((tmp / "scene.yaml").string() + ": cannot write");
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.summary_json = summary(o, dtm, m, secs).dump(2) + "\n";
    {
      std::ofstream f(tmp / "summary.json");
      f << r.summary_json;
      if (!f) throw InputError((tmp / "summary.json").string() + ": cannot write");
    }
    if (fs::exists(out)) fs::remove_all(out);
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  r.scene_file = (out / "scene.yaml").string();
  r.particles_file = (out / "particles.h5").string();
  r.summary_file = (out / "summary.json").string();
  r.boundary = m.boundary;
  r.fluid = m.fluid;
  for (const SourceReport& s : m.sources) r.source_volume += s.volume;
  return r;
}

}  // namespace sekiryu::terrain
