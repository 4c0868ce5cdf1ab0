// The scene text of prepared scenes, the materials file, and the atomic scene folder.
#include "scene_writer.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sekiryu/sim/snapshot_io.h"
#include "text_util.h"

namespace sekiryu::terrain::detail {
namespace fs = std::filesystem;
std::string shortest(double v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

int MaterialsFile::index(const std::string& name, const std::string& who) const {
  for (size_t k = 0; k < materials.size(); ++k)
    if (materials[k].name == name) return int(k);
  throw InputError(cat(who, ": unknown material '", name, "'; ", path, " defines: ", names()));
}

std::string MaterialsFile::names() const {
  std::string s;
  for (const Material& m : materials) s += cat(s.empty() ? "" : ", ", m.name);
  return s;
}

MaterialsFile read_materials_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(cat(path, ": no such materials file (--materials)"));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream t;
  t << in.rdbuf();
  return parse_materials_text(t.str(), path);
}

MaterialsFile parse_materials_text(const std::string& text, const std::string& path) {
  MaterialsFile f;
  f.path = path;
  f.text = text;
  if (!f.text.empty() && f.text.back() != '\n') f.text += '\n';
  YAML::Node root;
  try {
    root = YAML::Load(f.text);
  } catch (const YAML::Exception& e) {
    throw InputError(cat(path, ":", std::to_string(e.mark.line + 1), ": YAML syntax error: ", e.msg));
  }
  if (!root.IsMap() || !root["materials"])
    throw InputError(cat(path, ": expected a `materials:` list in the scene format (docs/scene.md)"));
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "materials")
      throw InputError(cat(path, ":", std::to_string(kv.first.Mark().line + 1), ": key '", key,
                           "': a materials file holds only the `materials:` list (docs/terrain.md)"));
  }
  f.materials = parse_materials(f.text, path);  // the scene reader's checks and messages
  if (f.materials.empty()) throw InputError(cat(path, ": the materials list is empty"));
  return f;
}

SceneConfig scene_config(const SceneText& t) {
  SceneConfig s;
  s.name = t.name;
  s.dimension = 3;
  s.dp = t.dp;
  s.gravity = {0, 0, -t.g};
  s.t_end = t.t_end;
  s.kernel.kind = KernelKind::wendland;
  s.kernel.h_over_dp = std::sqrt(3.0);
  s.eos.rho0 = t.rho0;
  s.eos.gamma = t.gamma;
  s.eos.c0 = t.c0;
  s.eos.zeta = t.zeta;
  s.viscosity.kind = ViscosityKind::artificial;
  s.viscosity.alpha = kPreparedAlpha;
  s.domain.min = Vec3d{t.domain_min[0], t.domain_min[1], t.domain_min[2]};
  s.domain.max = Vec3d{t.domain_max[0], t.domain_max[1], t.domain_max[2]};
  if (t.extrapolated_walls) s.walls.pressure = WallPressure::extrapolated;
  if (t.outflow) {
    s.domain.outflow.fill(true);
    s.domain.terrain_outflow = true;
  }
  for (size_t f = 0; f < 6; ++f) s.domain.outflow[f] = s.domain.outflow[f] || t.outflow_faces[f];
  s.output.every = t.output_every;
  s.particles_file = "particles.h5";
  if (t.crs) {
    s.georef.present = true;
    s.georef.crs = *t.crs;
    s.georef.geotransform = t.geotransform;
  }
  s.motions = t.motions;
  if (t.materials) s.materials = t.materials->materials;
  s.gauges = t.gauges;
  return s;
}

std::string scene_yaml(const SceneText& t) {
  SceneWriteOptions o;
  o.header = cat(t.header, "\nEvery physics key is written explicitly; edit freely, the particles stay valid while dp is kept.");
  o.comments = {{"eos.rho0", "boundary particles (and the fluid without materials)"},
                {"eos.c0", t.c0_note},
                {"domain", t.domain_note}};
  if (t.materials) o.comments.emplace_back("materials", cat("from ", t.materials->path));
  for (size_t k = 0; k < t.motion_notes.size(); ++k)
    o.comments.emplace_back(cat("motions[", std::to_string(k), "].name"), t.motion_notes[k]);
  return write_scene(scene_config(t), o);
}

void write_scene_folder(const std::string& out_s, bool overwrite, const ParticleSet& p, const SnapshotMeta& meta_in,
                        const std::string& yaml, const std::string& summary) {
  const fs::path out = fs::absolute(out_s).lexically_normal();
  if (fs::exists(out) && !overwrite)
    throw InputError(cat(out.string(), ": the output folder exists; remove it or pass --force"));
  fs::create_directories(out.parent_path());
  const fs::path tmp = out.parent_path() / cat(".", out.filename().string(), ".tmp-", std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    SnapshotMeta meta = meta_in;
    meta.scene_file = (out / "scene.yaml").string();
    write_snapshot((tmp / "particles.h5").string(), p, meta);
    auto write = [&](const char* name, const std::string& text) {
      std::ofstream f(tmp / name);
      f << text;
      f.close();
      if (!f) throw InputError(cat((tmp / name).string(), ": cannot write"));
    };
    write("scene.yaml", yaml);
    // The solver must accept what was written; its particle checks (material index, bed on
    // an erodible material, dp) are repeated here without reading the particles back.
    const SceneConfig s = load_scene((tmp / "scene.yaml").string());
    const size_t nmat = std::max<size_t>(1, s.materials.size());
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] >= nmat || (p.kind[i] == uint8_t(Kind::bed) && !s.materials[p.material[i]].erodible) ||
          (p.kind[i] == uint8_t(Kind::boundary_moving) && p.group[i] >= s.motions.size()))
        throw InputError(cat(out.string(), ": internal error: particle ", std::to_string(i),
                             " does not fit the written scene (material, bed or motion index)"));
    }
    write("summary.json", summary);
    if (fs::exists(out)) fs::remove_all(out);
    fs::rename(tmp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace sekiryu::terrain::detail
