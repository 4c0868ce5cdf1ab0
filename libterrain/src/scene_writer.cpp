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
namespace {

std::string vec3(double a, double b, double c) {
  return cat("[", shortest(a), ", ", shortest(b), ", ", shortest(c), "]");
}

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

}  // namespace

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
                           "': a materials file holds only the `materials:` list (it is copied verbatim into scene.yaml)"));
  }
  // The solver's parser, with the file's text first so its line numbers are the file's.
  const SceneConfig s = parse_scene(cat(f.text, "dp: 1\ntime: {end: 1}\nparticles: unused.h5\n"), path);
  f.materials = s.materials;
  if (f.materials.empty()) throw InputError(cat(path, ": the materials list is empty"));
  return f;
}

std::string scene_yaml(const SceneText& s) {
  std::ostringstream y;
  std::istringstream hdr(s.header);
  for (std::string line; std::getline(hdr, line);) y << "# " << line << "\n";
  y << "# Every physics key is written explicitly; edit freely, the particles stay valid while dp is kept.\n"
    << "name: " << yaml_quote(s.name) << "\n"
    << "dimension: 3\n"
    << "dp: " << shortest(s.dp) << "\n"
    << "gravity: " << vec3(0, 0, -s.g) << "\n"
    << "time:\n  end: " << shortest(s.t_end) << "\n"
    << "kernel:\n  type: wendland\n  h_over_dp: " << shortest(std::sqrt(3.0)) << "\n"
    << "eos:\n  rho0: " << shortest(s.rho0) << "          # boundary particles (and the fluid without materials)\n"
    << "  gamma: " << shortest(s.gamma) << "\n  c0: " << shortest(s.c0) << "            # " << s.c0_note << "\n"
    << "  zeta: " << shortest(s.zeta) << "\n  h_ref: 0\n"
    << "viscosity:\n  model: artificial\n  alpha: 0.1\n  nu: 1.0e-6\n  cs: 0.12\n  ci: 0.0066\n  boundary: true\n"
    << "density_diffusion:\n  model: fourtakas\n  delta: 0.1\n"
    << "integrator:\n  scheme: symplectic\n  verlet_ns: 40\n  cfl: 0.2\n  viscous_dt_coef: 0.125\n"
    << "  dt_fixed: 0\n  dt_min: 1.0e-9\n"
    << "neighbours:\n  cells_per_support: 2\n"
    << "domain:                # " << s.domain_note << "\n"
    << "  min: " << vec3(s.domain_min[0], s.domain_min[1], s.domain_min[2]) << "\n"
    << "  max: " << vec3(s.domain_max[0], s.domain_max[1], s.domain_max[2]) << "\n"
    << "  periodic: []\n"
    << "output:\n  every: " << shortest(s.output_every) << "\n  vtk: true\n"
    << "particles: particles.h5\n";
  if (s.crs) {
    y << "georef:\n  crs: " << yaml_quote(*s.crs) << "\n  geotransform: [";
    for (int k = 0; k < 6; ++k) y << (k ? ", " : "") << shortest(s.geotransform[size_t(k)]);
    y << "]\n";
  }
  y << s.motions;
  if (s.materials) y << "# materials: verbatim from " << s.materials->path << "\n" << s.materials->text;
  return y.str();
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
