// The USGS debris-flow flume on a lattice that follows the bed: particles sit at along-bed
// distance s = k dp, across y = (j + 1/2) dp - W/2 and bed-normal offset n = l dp, mapped
// through the bed's centre line C(s) and normal N(s). The straight chute is then an exact
// (rotated) lattice; in the transition the spacing at height n changes by the factor
// 1 - n dtheta/ds (<= 7% at the top of the walls).
#include "sekiryu/terrain/flume.h"
#include "sekiryu/terrain/flume_profile.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "scene_writer.h"
#include "sekiryu/sim/scene.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/generate.h"
#include "text_util.h"

namespace sekiryu::terrain {
// Defaults for a run without --materials: data/materials/usgs-flume.yaml, built in.
extern const char* const kUsgsFlumeMaterials;

namespace {

using detail::cat;
using detail::num;
constexpr double kG = 9.81, kGamma = 7;



}  // namespace

PrepareResult prepare_usgs_flume(const FlumeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const double dp = o.dp;
  if (!(dp > 0) || !std::isfinite(dp)) throw InputError(cat("--dp = ", num(dp), " m: must be > 0"));
  if (o.out.empty()) throw InputError("--out: an output folder is required");
  const double bed_depth = o.bed_depth.value_or(0.12);
  if (!(bed_depth > 0)) throw InputError(cat("--bed-depth = ", num(bed_depth), " m: must be > 0"));
  if (!(o.gate_speed > 0)) throw InputError(cat("--gate-speed = ", num(o.gate_speed), " m/s: must be > 0"));
  if (!(o.t_end > 0)) throw InputError(cat("--t-end = ", num(o.t_end), " s: must be > 0"));
  if (!(o.zeta > 0)) throw InputError(cat("--zeta = ", num(o.zeta), ": must be > 0"));
  const int ny = int(std::lround(o.width / dp));
  if (ny < 2) throw InputError(cat("--dp = ", num(dp), " m: the 2 m channel needs at least 2 particles across"));

  // Materials: the file's, or the defaults, validated by the solver's parser either way.
  const detail::MaterialsFile mats =
      o.materials.empty() ? detail::parse_materials_text(kUsgsFlumeMaterials, "built-in data/materials/usgs-flume.yaml")
                          : detail::read_materials_file(o.materials);
  int src_mat = -1, bed_mat = -1;
  for (size_t k = 0; k < mats.materials.size(); ++k) {
    if (src_mat < 0 && !mats.materials[k].erodible) src_mat = int(k);
    if (bed_mat < 0 && mats.materials[k].erodible) bed_mat = int(k);
  }
  if (!o.source_material.empty()) src_mat = mats.index(o.source_material, "--source-material");
  if (!o.bed_material.empty()) bed_mat = mats.index(o.bed_material, "--bed-material");
  if (src_mat < 0 || mats.materials[size_t(src_mat)].erodible)
    throw InputError(cat(mats.path, ": the source needs a non-erodible material (--source-material)"));
  if (!o.no_bed && (bed_mat < 0 || !mats.materials[size_t(bed_mat)].erodible))
    throw InputError(cat(mats.path, ": the bed needs an erodible material (--bed-material), or pass --no-bed"));
  const double rho_src = mats.materials[size_t(src_mat)].rho0;
  const double rho_bed = o.no_bed ? rho_src : mats.materials[size_t(bed_mat)].rho0;

  const FlumeProfile pr = FlumeProfile::make(o.length, o.slope_deg, o.pad_slope_deg, o.transition_start, o.transition_end, o.pad_length);
  const double w_eff = ny * dp;  // between the walls' inner faces (dp/2 inside the wall particles)

  // The source: a wedge behind the gate under a horizontal free surface, depth h0 + s tan(theta)
  // at the gate (s = 0) thinning upslope: V = W h0^2 / (2 tan(theta)).
  const double h0 = std::sqrt(2 * o.source_volume * pr.a / w_eff);
  if (h0 + dp > o.gate_height)
    throw InputError(cat("the source wedge is ", num(h0), " m deep at the gate, above the gate (", num(o.gate_height), " m)"));

  const int64_t k_top = int64_t(std::ceil(pr.s_top / dp - 1e-9)), k_end = int64_t(std::floor(pr.s_end / dp + 1e-9));
  const int L = o.layers;
  const int pad_half = int(std::floor(0.5 * o.pad_width / dp));
  auto y_of = [&](int j) { return (j + 0.5) * dp - 0.5 * w_eff; };
  // Columns across the pad, in the channel's j numbering.
  const int pj0 = std::min(-L, ny / 2 - pad_half), pj1 = std::max(ny + L - 1, ny / 2 + pad_half - 1);

  ParticleSet p;
  size_t n_fixed = 0, n_moving = 0, n_bed = 0, n_fluid = 0;
  double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300, ymax = 0;
  // Two passes: count, then fill.
  for (int pass = 0; pass < 2; ++pass) {
    const bool fill = pass == 1;
    size_t at = 0;
    if (fill) {
      p.resize(n_fixed + n_moving + n_bed + n_fluid);
    } else {
      n_fixed = n_moving = n_bed = n_fluid = 0;
    }
    auto put = [&](double s, int j, double n, Kind kind, float rho, uint8_t mat) {
      if (!fill) {
        (kind == Kind::boundary_fixed ? n_fixed : kind == Kind::boundary_moving ? n_moving : kind == Kind::bed ? n_bed : n_fluid)++;
        return;
      }
      double cx, cz;
      pr.centre(s, cx, cz);
      const double th = pr.theta(s);
      const double x = cx + n * std::sin(th), z = cz + n * std::cos(th), y = y_of(j);
      p.pos[at] = {x, y, z};
      p.vel[at] = {0, 0, 0};
      p.rho[at] = rho;
      p.id[at] = uint32_t(at);
      p.kind[at] = uint8_t(kind);
      p.group[at] = 0;
      p.material[at] = mat;
      xmin = std::min(xmin, x); xmax = std::max(xmax, x);
      zmin = std::min(zmin, z); zmax = std::max(zmax, z);
      ymax = std::max(ymax, std::abs(y));
      ++at;
    };
    const float rho_b = float(rho_src);
    for (int64_t k = k_top; k <= k_end; ++k) {
      const double s = double(k) * dp;
      const bool pad = s > pr.te + 1e-9;
      // Floor: layers under the bed surface, across the channel and its walls (or the pad).
      const int j0 = pad ? pj0 : -L, j1 = pad ? pj1 : ny + L - 1;
      for (int j = j0; j <= j1; ++j)
        for (int l = 0; l < L; ++l) put(s, j, -l * dp, Kind::boundary_fixed, rho_b, 0);
      if (pad) continue;
      // Walls, taller around the reservoir.
      const double hw = s < 0 ? o.reservoir_wall_height : o.wall_height;
      const int nw = int(std::lround(hw / dp));
      for (int j = -L; j < 0; ++j)
        for (int l = 1; l <= nw; ++l) put(s, j, l * dp, Kind::boundary_fixed, rho_b, 0);
      for (int j = ny; j < ny + L; ++j)
        for (int l = 1; l <= nw; ++l) put(s, j, l * dp, Kind::boundary_fixed, rho_b, 0);
      // The headgate, `layers` thick downstream of s = 0.
      if (k >= 0 && k < L) {
        const int ng = int(std::lround(o.gate_height / dp));
        for (int j = 0; j < ny; ++j)
          for (int l = 1; l <= ng; ++l) put(s, j, l * dp, Kind::boundary_moving, rho_b, 0);
      }
    }
    // Source and bed: volume matched by particle count, spread over their columns in
    // proportion to the target depth (the wedge) or evenly (the bed).
    struct MassCol { int64_t k; int j; double w; };
    std::vector<MassCol> src_cols, bed_cols;
    for (int64_t k = -1; double(k) * dp > -h0 / pr.a; --k) {
      const double h = h0 + double(k) * dp * pr.a;
      for (int j = 0; j < ny; ++j) src_cols.push_back({k, j, h});
    }
    if (!o.no_bed)
      for (int64_t k = int64_t(std::ceil(o.bed_start / dp - 1e-9)); double(k) * dp < o.bed_end - 1e-9; ++k)
        for (int j = 0; j < ny; ++j) bed_cols.push_back({k, j, 1.0});
    // c0 from the deepest column (the wedge at the gate).
    const double c0 = o.zeta * std::sqrt(kG * (std::floor(h0 / dp) + 1) * dp);
    auto put_mass = [&](const std::vector<MassCol>& cols, double volume, Kind kind, double rho0, uint8_t mat) {
      const size_t n = size_t(std::llround(volume / (dp * dp * dp)));
      double wsum = 0;
      for (const MassCol& c : cols) wsum += c.w;
      double cum = 0;
      size_t given = 0;
      for (const auto& [k, j, w] : cols) {
        cum += w;
        const size_t upto = size_t(std::llround(double(n) * cum / wsum));
        const int nc = int(upto - given);
        given = upto;
        const double s = double(k) * dp;
        const double cth = std::cos(pr.theta(s));
        const double top = (nc + 0.5) * dp;
        for (int l = 1; l <= nc; ++l)
          put(s, j, l * dp, kind, float(tait_density(rho0, rho0 * kG * cth * (top - l * dp), c0, kGamma)), mat);
      }
      return n;
    };
    put_mass(src_cols, o.source_volume, Kind::fluid, rho_src, uint8_t(src_mat));
    if (!o.no_bed) put_mass(bed_cols, (o.bed_end - o.bed_start) * o.width * bed_depth, Kind::bed, rho_bed, uint8_t(bed_mat));
    if (!fill) {
      const size_t total = n_fixed + n_moving + n_bed + n_fluid;
      if (total > o.max_particles)
        throw InputError(cat("the USGS flume needs ", std::to_string(total), " particles at dp = ", num(dp),
                             " m (about ", num(double(total) * 150 / 1073741824.0), " GiB), more than the limit of ",
                             std::to_string(o.max_particles), "; raise dp or --max-particles"));
    }
    if (fill) {
      // Scene and summary.
      const double t_open = (o.gate_height + dp) / o.gate_speed;
      const double th = std::atan(pr.a);
      const std::string name = o.name.empty() ? std::filesystem::path(o.out).lexically_normal().filename().string() : o.name;
      detail::SceneText t;
      t.header = "The USGS debris-flow flume (Iverson et al. 2011), generated by `sekiryu prepare --usgs-flume`\n"
                 "(docs/terrain.md). Local frame: x downslope (m, horizontal), y across, z up; the headgate's foot\n"
                 "at the origin. Along-bed distance s = the papers' x; bed x = 6 .. 53 m; gauges at s = 32, 66 m.";
      t.name = name;
      t.dp = dp; t.rho0 = rho_src; t.gamma = kGamma; t.zeta = o.zeta; t.c0 = c0; t.g = kG;
      t.c0_note = "zeta sqrt(g * the source's depth at the gate)";
      t.t_end = o.t_end;
      t.output_every = o.output_every;
      const double lift = t_open * o.gate_speed;
      t.domain_min = {xmin - 2 * dp, -ymax - 2 * dp, zmin - 2 * dp};
      t.domain_max = {xmax + 2 * dp, ymax + 2 * dp, zmax + lift + 10 * dp};
      t.domain_note = "the flume's bounding box; above it room for the lifted gate";
      const double vx = o.gate_speed * std::sin(th), vz = o.gate_speed * std::cos(th);
      t.motions = {Motion{"headgate", {vx, 0, vz}, 0, t_open}};
      t.motion_notes = {cat("lifts along the bed normal, clear of the flow after ", num(t_open), " s")};
      t.materials = &mats;
      // The flow may leave off the pad's end, sides and edge (it runs out before, but a runaway
      // particle must not stop the run); it cannot leave upward.
      t.outflow_faces = {false, true, true, true, true, false};
      // The papers' gauges on the centre line, on the floor's surface (half a spacing above the top
      // boundary row, under the bed): flow depth, basal pressure and pore pressure.
      for (double sg : {32.0, 66.0}) {
        double cx, cz;
        pr.centre(sg, cx, cz);
        const double thg = pr.theta(sg);
        GaugeConfig g;
        g.name = cat("s", num(sg));
        g.type = GaugeKind::point;
        g.position = {cx + 0.5 * dp * std::sin(thg), 0.0, cz + 0.5 * dp * std::cos(thg)};
        t.gauges.push_back(g);
      }
      SnapshotMeta meta;
      meta.dp = dp;
      meta.dimension = 3;
      meta.h = std::sqrt(3.0) * dp;
      meta.rho0 = rho_src;
      meta.mass = rho_src * dp * dp * dp;
      meta.scene = name;
      nlohmann::json js;
      js["case"] = "usgs-flume";
      js["dp"] = dp;
      js["layers"] = L;
      js["counts"] = {{"boundary_fixed", n_fixed}, {"boundary_moving", n_moving}, {"fluid", n_fluid}, {"bed", n_bed},
                      {"total", p.size()}};
      const double dp3 = dp * dp * dp;
      js["counts_by_material"] = nlohmann::json::array();
      js["counts_by_material"].push_back({{"material", mats.materials[size_t(src_mat)].name}, {"fluid", n_fluid}, {"bed", 0},
                                          {"volume_m3", double(n_fluid) * dp3}});
      if (!o.no_bed)
        js["counts_by_material"].push_back({{"material", mats.materials[size_t(bed_mat)].name}, {"fluid", 0}, {"bed", n_bed},
                                            {"volume_m3", double(n_bed) * dp3}});
      js["source_volume_m3"] = double(n_fluid) * dp3;
      js["source_target_volume_m3"] = o.source_volume;
      js["source_depth_at_gate_m"] = h0;
      js["bed_volume_m3"] = double(n_bed) * dp3;
      js["bed_target_volume_m3"] = o.no_bed ? 0.0 : (o.bed_end - o.bed_start) * o.width * bed_depth;
      js["bed"] = {{"s_from_m", o.bed_start}, {"s_to_m", o.bed_end}, {"depth_m", o.no_bed ? 0.0 : bed_depth}};
      js["channel"] = {{"length_m", o.length}, {"slope_deg", o.slope_deg}, {"width_m", o.width}, {"effective_width_m", w_eff},
                       {"wall_height_m", o.wall_height}, {"transition_s_m", {pr.ts, pr.te}},
                       {"pad_slope_deg", o.pad_slope_deg}, {"pad_length_m", o.pad_length}, {"pad_width_m", o.pad_width}};
      js["gate"] = {{"speed_m_per_s", o.gate_speed}, {"opening_s", t_open}, {"height_m", o.gate_height}};
      js["materials_file"] = mats.path;
      js["bbox"] = {{"min", {xmin, -ymax, zmin}}, {"max", {xmax, ymax, zmax}}};
      js["c0_m_per_s"] = c0;
      js["memory_estimate_bytes"] = double(p.size()) * 150;
      js["prepare_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      PrepareResult r;
      r.summary_json = js.dump(2) + "\n";
      detail::write_scene_folder(o.out, o.overwrite, p, meta, detail::scene_yaml(t), r.summary_json);
      const auto out = std::filesystem::absolute(o.out).lexically_normal();
      r.scene_file = (out / "scene.yaml").string();
      r.particles_file = (out / "particles.h5").string();
      r.summary_file = (out / "summary.json").string();
      r.boundary = n_fixed;
      r.moving = n_moving;
      r.fluid = n_fluid;
      r.bed = n_bed;
      r.source_volume = double(n_fluid) * dp3;
      r.bed_volume = double(n_bed) * dp3;
      return r;
    }
  }
  throw InputError("unreachable");
}

}  // namespace sekiryu::terrain
