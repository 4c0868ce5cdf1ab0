// sekiryu_measure: the measurement runner. Runs the validation cases of tests/cases/ (the scenes
// the CI tests run at fixed resolutions) over resolutions and settings given on the command line
// or in a sweep file, prints each result line and a table, and writes JSON. Not a test: it asserts
// nothing and is not registered with ctest; its figures feed docs/validation.md and
// docs/performance.md. Usage: sekiryu_measure --help.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/post_cases.h"
#include "cases/rheology_cases.h"
#include "sekiryu/post/files.h"
#include "sekiryu/post/runout.h"
#include "sekiryu/post/run_files.h"
#include "sekiryu/sim/snapshot_io.h"
#include "sekiryu/terrain/flume_profile.h"
#include "sekiryu/sim/engine.h"

namespace {
using namespace sekiryu;
using namespace sekiryu::cases;
using json = nlohmann::ordered_json;

// A run's parameters: key -> value (lists comma-separated). Every key given must be read.
class Params {
 public:
  // soft: a key the command line gives to every run of a sweep; a run whose case has no use for
  // it ignores it.
  void set(const std::string& k, const std::string& v, bool soft = false) {
    kv_[k] = v;
    if (soft) soft_.insert(k);
    else soft_.erase(k);
  }
  bool used(const std::string& k) const { return used_.count(k) > 0; }
  bool has(const std::string& k) const { return kv_.count(k) > 0; }
  const std::map<std::string, std::string>& items() const { return kv_; }
  std::string str(const std::string& k, const std::string& dflt) {
    used_.insert(k);
    const auto it = kv_.find(k);
    return it == kv_.end() ? dflt : it->second;
  }
  double num(const std::string& k, double dflt) {
    const std::string s = str(k, "");
    return s.empty() ? dflt : to_num(k, s);
  }
  bool flag(const std::string& k, bool dflt) {
    const std::string s = str(k, "");
    if (s.empty()) return dflt;
    if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "0" || s == "no" || s == "off") return false;
    throw std::invalid_argument(k + ": not a boolean: '" + s + "'");
  }
  std::vector<std::string> strs(const std::string& k, const std::string& dflt) {
    std::vector<std::string> out;
    std::stringstream ss(str(k, dflt));
    for (std::string t; std::getline(ss, t, ',');) {
      t.erase(0, t.find_first_not_of(" "));
      t.erase(t.find_last_not_of(" ") + 1);
      if (!t.empty()) out.push_back(t);
    }
    return out;
  }
  std::vector<double> nums(const std::string& k, const std::string& dflt) {
    std::vector<double> out;
    for (const std::string& t : strs(k, dflt)) out.push_back(to_num(k, t));
    return out;
  }
  std::vector<int> ints(const std::string& k, const std::string& dflt) {
    std::vector<int> out;
    for (double v : nums(k, dflt)) out.push_back(int(std::lround(v)));
    return out;
  }
  void check_all_used(const std::string& what) const {
    for (const auto& [k, v] : kv_)
      if (!used_.count(k) && !soft_.count(k)) throw std::invalid_argument(what + ": unknown parameter '" + k + "'");
  }
  json to_json() const {
    json j = json::object();
    for (const auto& [k, v] : kv_) j[k] = v;
    return j;
  }

 private:
  static double to_num(const std::string& k, const std::string& s) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end) throw std::invalid_argument(k + ": not a number: '" + s + "'");
    return v;
  }
  std::map<std::string, std::string> kv_;
  std::set<std::string> used_, soft_;
};

double pct(double v, double ref) { return 100 * (v - ref) / ref; }

PairMean pair_mean(const std::string& s) {
  if (s == "harmonic") return PairMean::harmonic;
  if (s == "arithmetic") return PairMean::arithmetic;
  if (s == "geometric") return PairMean::geometric;
  throw std::invalid_argument("pair_mean: harmonic | geometric | arithmetic, not '" + s + "'");
}
WallVelocity wall_velocity(const std::string& s) {
  if (s == "own") return WallVelocity::own;
  if (s == "extrapolated") return WallVelocity::extrapolated;
  throw std::invalid_argument("wall velocity: own | extrapolated, not '" + s + "'");
}
const char* wall_velocity_name(WallVelocity w) { return w == WallVelocity::own ? "own" : "extrapolated"; }

// The knobs every case may take: device, profile, and the material / integrator settings.
Knobs knobs(Params& p) {
  Knobs k;
  k.device = parse_device(p.str("device", "cpu"));
  k.profile = p.flag("profile", false);
  return k;
}
void material_knobs(Params& p, Knobs& k) {
  const std::string vg = p.str("velocity_gradient", "kernel");
  if (vg != "kernel" && vg != "corrected") throw std::invalid_argument("velocity_gradient: kernel | corrected");
  k.velocity_gradient = vg == "corrected" ? VelocityGradient::corrected : VelocityGradient::kernel;
  k.shear_modulus = p.num("shear_modulus", 0);
}

using Rows = std::vector<json>;

// ---- cases ---------------------------------------------------------------------------------

// Plane Poiseuille flow (RheologyPoiseuille.*): plug speed and flow rate against the exact ones.
Rows channel_case(Params& p) {
  Knobs k = knobs(p);
  Channel c;
  const std::string law = p.str("law", "bingham");
  if (law == "bingham") {
    c.law = RheologyKind::bingham;
  } else if (law == "herschel-bulkley") {
    c.law = RheologyKind::herschel_bulkley;
    c.n = 0.5;
  } else if (law == "newtonian") {
    c.law = RheologyKind::newtonian;
    c.tau_y = 0;
  } else {
    throw std::invalid_argument("law: bingham | herschel-bulkley | newtonian");
  }
  c.n = p.num("n", c.n);
  c.tau_y = p.num("tau_y", c.tau_y);
  c.K = p.num("K", c.K);
  c.mean = pair_mean(p.str("pair_mean", "harmonic"));
  c.walls = wall_velocity(p.str("walls", "own"));
  c.renormalise = p.flag("renormalise", false);
  const double t_end = p.num("t_end", 3.0);
  const auto cells = p.ints("cells", "10,20");
  const auto mu_maxes = p.nums("mu_max", "100");
  const auto hdps = p.nums("h_over_dp", "0");
  p.check_all_used("channel");
  const double up = c.plug(), q = c.flow_rate();
  const std::string name = law + ", " + p.str("pair_mean", "harmonic") + " mean, " + wall_velocity_name(c.walls) +
                           " walls" + (c.renormalise ? ", renormalised" : "");
  std::printf("  %s: exact plug %.5f m/s, Q %.5e m2/s (y0 = %.4f m)\n", name.c_str(), up, q, c.y0());
  Rows rows;
  for (const double hdp : hdps)
    for (const double mu_max : mu_maxes)
      for (const int n : cells) {
        const ChannelResult r = run_channel(c, n, mu_max, t_end, hdp, k);
        std::printf("  %s cells %d mu_max %g h/dp %.3f: plug %.5f (%+.2f%%), Q %.5e (%+.2f%%); %ld steps, %.1f s wall\n",
                    name.c_str(), n, mu_max, hdp > 0 ? hdp : std::sqrt(2.0), r.plug, pct(r.plug, up), r.q, pct(r.q, q),
                    r.steps, r.wall);
        rows.push_back({{"cells", n}, {"mu_max", mu_max}, {"h_over_dp", hdp > 0 ? hdp : std::sqrt(2.0)},
                        {"plug", r.plug}, {"plug_exact", up}, {"plug_err_pct", pct(r.plug, up)}, {"Q", r.q},
                        {"Q_err_pct", pct(r.q, q)}, {"t", r.t}, {"steps", r.steps}, {"wall_s", r.wall}});
      }
  return rows;
}

// The mu(I) layer on an incline against Bagnold (RheologyIncline.MuIGranularLayerFlowsAtBagnoldsProfile).
Rows bagnold_case(Params& p) {
  Knobs k = knobs(p);
  material_knobs(p, k);
  k.cfl = p.num("cfl", 0);
  const auto rows_list = p.ints("rows", "10");
  const auto alphas = p.nums("alpha", "0.02");
  const double t_end = p.num("t_end", 6.0);
  const bool mu_i = p.flag("mu_i", true);
  const WallVelocity wv = wall_velocity(p.str("wall_velocity", "extrapolated"));
  p.check_all_used("bagnold");
  Rows out;
  for (const double alpha : alphas)
    for (const int rows : rows_list) {
      const Bagnold b = bagnold_layer(rows, alpha, t_end, mu_i, wv, k);
      std::printf("  mu(I) incline, %d rows, alpha %.3f: surface %.4f m/s, Bagnold %.4f m/s (%+.2f%%), with the model's "
                  "finite G %.4f m/s (%+.2f%%), profile rms %.2f%%, %+.2f%% over the last 1 s; %ld steps, %.1f s wall\n",
                  rows, alpha, b.surface, b.exact, pct(b.surface, b.exact), b.exact_g, pct(b.surface, b.exact_g),
                  100 * b.profile_err, 100 * b.accel, b.steps, b.wall);
      out.push_back({{"rows", rows}, {"alpha", alpha}, {"surface", b.surface}, {"bagnold", b.exact},
                     {"err_pct", pct(b.surface, b.exact)}, {"finite_g", b.exact_g},
                     {"err_finite_g_pct", mu_i ? pct(b.surface, b.exact_g) : 0.0}, {"profile_rms_pct", 100 * b.profile_err},
                     {"last_1s_pct", 100 * b.accel}, {"steps", b.steps}, {"wall_s", b.wall}});
    }
  return out;
}

// The sliding layer's Coulomb stop (GranularSliding.LayerStopsAtCoulombDistance).
Rows sliding_case(Params& p) {
  Knobs k = knobs(p);
  const auto rows_list = p.ints("rows", "2,4,8,16");
  const auto walls = p.strs("wall_velocity", "own,extrapolated");
  const double H = p.num("H", 0.02);
  p.check_all_used("sliding");
  Rows out;
  for (const std::string& w : walls)
    for (const int rows : rows_list) {
      const Slide r = sliding_layer(rows, wall_velocity(w), H, k);
      std::printf("  sliding layer %.3f m, %d rows, wall velocity %s: stops after %.4f m (Coulomb %.4f m, %+.1f%%), mean "
                  "speed %.4f m/s at 0.2 s\n", H, rows, w.c_str(), r.distance, r.exact, pct(r.distance, r.exact), r.speed_end);
      out.push_back({{"wall_velocity", w}, {"rows", rows}, {"H", H}, {"distance", r.distance}, {"coulomb", r.exact},
                     {"err_pct", pct(r.distance, r.exact)}, {"speed_end", r.speed_end}});
    }
  return out;
}

// Granular column collapse against the published band (GranularCollapse.*): model mohr-coulomb
// (the held, erodible column), elastoplastic, or mu-i (elastoplastic with glass-bead mu(I)).
Rows collapse_case(Params& p) {
  Knobs k = knobs(p);
  const std::string model = p.str("model", "elastoplastic");
  if (model != "mohr-coulomb" && model != "elastoplastic" && model != "mu-i")
    throw std::invalid_argument("model: mohr-coulomb | elastoplastic | mu-i");
  const bool ep = model != "mohr-coulomb", mu_i = model == "mu-i";
  if (ep) {
    material_knobs(p, k);
    if (p.has("alpha")) k.alpha = p.num("alpha", 0.1);
    if (p.has("wall_velocity")) k.wall_velocity = wall_velocity(p.str("wall_velocity", ""));
    k.glass_beads = p.flag("glass_beads", false);
  }
  const auto aspects = p.nums("aspect", "0.5,2");
  const auto rows_list = p.ints("rows", "20");
  const double H0 = 0.1;
  // deposit: materials[].deposit_speed = 0.1 sqrt(g H0) (the Mohr-Coulomb column's deposition)
  const double vd = p.flag("deposit", false) ? 0.1 * std::sqrt(9.81 * H0) : 0.0;
  const double late = p.num("late", 8);
  p.check_all_used("collapse");
  Rows out;
  for (const double a : aspects) {
    const double lo = a < 1 ? 0.6 : 2.4, hi = a < 1 ? 0.8 : 3.5;  // Lajeunesse 2005, Lube 2005
    for (const int n : rows_list) {
      const auto t0 = std::chrono::steady_clock::now();
      const Collapse c = collapse(a, H0, n, vd, late, ep, mu_i, k);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double growth = c.runout_mid > 0 ? (c.runout_late - c.runout_mid) / c.runout_mid : 0.0;
      const bool in_band = c.runout_late > lo && c.runout_late < hi && (a > 1 || c.height_late > 1.0 - 1.0 / n);
      std::printf("  %s a = %.1f, %d rows: dL/L0 %.3f at 2.5, %.3f at %g, %.3f at %g sqrt(H0/g) (band %.1f-%.1f: %s; "
                  "%+.2f%% over the last 2), H/H0 %.3f at 2.5, %.3f at %g; %.1f s wall\n",
                  model.c_str(), a, n, c.runout, c.runout_mid, late - 2, c.runout_late, late, lo, hi,
                  in_band ? "in" : "MISS", 100 * growth, c.height, c.height_late, late, wall);
      out.push_back({{"model", model}, {"aspect", a}, {"rows", n}, {"runout_2.5", c.runout}, {"runout_mid", c.runout_mid},
                     {"runout_late", c.runout_late}, {"band_lo", lo}, {"band_hi", hi}, {"in_band", in_band},
                     {"growth_pct", 100 * growth}, {"height_2.5", c.height}, {"height_late", c.height_late},
                     {"wall_s", wall}});
    }
  }
  return out;
}

// Granular step collapse onto an erodible bed (GranularStepCollapse.*).
Rows step_collapse_case(Params& p) {
  const Knobs k = knobs(p);
  const auto rows_list = p.ints("rows", "20");
  const auto phis = p.nums("phi_bed", "30,10");
  p.check_all_used("step-collapse");
  Rows out;
  for (const int rows : rows_list)
    for (const double phi : phis) {
      double t = 0;
      const double v = step_collapse_bed_moved(phi, rows, &t, k);
      std::printf("  step collapse, %d rows, phi_bed %g: bed area moved more than dp at t = %.3f s: %.3e m2/m\n", rows, phi,
                  t, v);
      out.push_back({{"rows", rows}, {"phi_bed", phi}, {"t", t}, {"bed_moved_m2", v}});
    }
  return out;
}

// The Louvain erosional dam break (formerly RheologyLouvain.DISABLED_ErosionalDamBreakRunsAndProfiles).
Rows louvain_case(Params& p) {
  const Knobs k = knobs(p);
  const auto rows_list = p.ints("rows", "6");
  const auto hdps = p.nums("h_over_dp", "0");
  p.check_all_used("louvain");
  Rows out;
  for (const double hdp : hdps)
    for (const int rows : rows_list) {
      const Louvain l = louvain_dam_break(rows, hdp, k);
      out.push_back({{"rows", rows}, {"h_over_dp", hdp > 0 ? hdp : std::sqrt(2.0)}, {"particles", l.particles},
                     {"t", l.time}, {"steps", l.steps}, {"entrained", l.entrained}, {"moved_2mm_m2", l.moved_2mm},
                     {"moved_5mm_m2", l.moved_5mm}, {"moved_20mm_m2", l.moved_20mm}});
    }
  return out;
}

// The two-layer pore-pressure dam break (thesis 4.4.1, Table 4.1; docs/validation.md).
Rows pore_dambreak_case(Params& p) {
  const Knobs k = knobs(p);
  const auto rows_list = p.ints("rows", "6");
  const std::string form = p.str("form", "thesis"), lap = p.str("laplacian", "naive");
  const double t_end = p.num("t_end", 1.0), every = p.num("every", 0.05);
  p.check_all_used("pore-dambreak");
  if (form != "thesis" && form != "storage" && form != "off")
    throw std::invalid_argument("pore-dambreak: form is thesis, storage or off (3.16), not " + form);
  if (lap != "naive" && lap != "brookshaw") throw std::invalid_argument("pore-dambreak: laplacian is naive or brookshaw, not " + lap);
  Rows out;
  for (const int rows : rows_list) {
    const PoreDamBreak d = pore_dam_break(rows, form == "thesis" ? PoreForm::thesis : form == "storage" ? PoreForm::storage : PoreForm::off,
                                          lap == "naive" ? PoreLaplacian::naive : PoreLaplacian::brookshaw, t_end, every, k);
    // The peak of the excess under the column and the time it falls to a tenth of it.
    size_t at = 0;
    for (size_t i = 0; i < d.series.size(); ++i)
      if (d.series[i].excess_under > d.series[at].excess_under) at = i;
    double decay = -1;
    for (size_t i = at; i < d.series.size(); ++i)
      if (d.series[i].excess_under <= 0.1 * d.series[at].excess_under) { decay = d.series[i].t; break; }
    std::printf("  peak excess under the column %.1f Pa at t %.3f s; down to a tenth by t %s s; %ld steps, %.1f s wall\n",
                d.series[at].excess_under, d.series[at].t, decay < 0 ? "(not by t_end)" : std::to_string(decay).c_str(), d.steps,
                d.wall);
    out.push_back({{"rows", rows}, {"form", form}, {"laplacian", lap}, {"particles", d.particles}, {"steps", d.steps},
                   {"wall_s", d.wall}, {"peak_excess_under_Pa", d.series[at].excess_under}, {"peak_t", d.series[at].t},
                   {"decay_tenth_t", decay}, {"entrained_end", d.series.back().entrained},
                   {"max_ratio_end", d.series.back().ratio_max}});
  }
  return out;
}

// The settled tank's wall pair force (formerly DISABLED_Jet.HydrostaticWallPairForce).
Rows wall_force_case(Params& p) {
  const long steps = long(p.num("steps", 20000));
  if (parse_device(p.str("device", "cpu")) != Device::cpu) throw std::invalid_argument("hydrostatic-wall-force runs on the CPU");
  p.check_all_used("hydrostatic-wall-force");
  const WallForce w = hydrostatic_wall_pair_force(steps);
  return {{{"steps", steps}, {"t", w.time}, {"H", w.H}, {"exact_N_per_m", w.exact}, {"dbc_pct", pct(w.dbc, w.exact)},
           {"pair1_pct", pct(w.pair1, w.exact)}, {"pair3_pct", pct(w.pair3, w.exact)}}};
}

// Export and render timings on a synthetic run (formerly DISABLED_Bench.ExportAndRender).
Rows bench_products_case(Params& p) {
  const size_t n = size_t(p.num("particles", 150000));
  const std::string keep = p.str("keep", "");
  const bool no_vdb = p.flag("no_vdb", false);
  p.str("device", "cpu");  // export and render run on the CPU and EGL whatever the device
  p.check_all_used("bench-products");
  const auto t0 = std::chrono::steady_clock::now();
  bench_products(n, keep, no_vdb);
  return {{{"particles", n}, {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}}};
}

// A finished USGS flume run (`sekiryu prepare --usgs-flume`): the figures of Iverson et al. 2011
// (shared/reference/usgs_flume_iverson2011.csv) from its snapshots, along the bed (s from the
// headgate, terrain/flume_profile.h). Front: the along-bed position below which all but 0.1% (at
// least 3) of the fluid particles lie, so that a few splashed particles do not set it. S: the
// front's speed between s = 60 and 70 m (linear between snapshots) over the bare-bed 9.8 m/s. V:
// the largest fluid volume of the run (source and entrained bed, dp^3 each) over the 6 m3 source:
// the flow grows by entrainment and loses only what leaves the domain. Runout: the farthest front
// of the run.
Rows flume_case(Params& p) {
  const std::string run = p.str("run", "");
  const double s_a = p.num("s_a", 60), s_b = p.num("s_b", 70), bare = p.num("bare_speed", 9.8), source = p.num("source", 6);
  const std::string label = p.str("label", "");
  p.str("device", "cpu");
  p.check_all_used("flume");
  if (run.empty()) throw std::invalid_argument("flume: --run DIR (a flume run folder with snapshots/) is required");
  const terrain::FlumeProfile pr = terrain::FlumeProfile::make();
  struct Sample {
    double t, front, volume;
  };
  std::vector<Sample> series;
  for (const std::string& f : post::list_snapshots(run)) {
    SnapshotMeta m;
    const ParticleSet ps = read_snapshot(f, &m);
    std::vector<double> s;
    for (size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == uint8_t(Kind::fluid)) s.push_back(pr.along(ps.pos[i].x, ps.pos[i].z));
    if (s.empty()) continue;
    const size_t k = std::max<size_t>(3, s.size() / 1000);
    const size_t at = s.size() > k ? s.size() - 1 - k : 0;
    std::nth_element(s.begin(), s.begin() + long(at), s.end());
    series.push_back({m.time, s[at], double(s.size()) * m.dp * m.dp * m.dp / source});
  }
  if (series.empty()) throw std::invalid_argument("flume: " + run + " has no snapshot with fluid");
  auto crossing = [&](double sx) {
    for (size_t i = 1; i < series.size(); ++i)
      if (series[i - 1].front < sx && series[i].front >= sx)
        return series[i - 1].t + (sx - series[i - 1].front) / (series[i].front - series[i - 1].front) * (series[i].t - series[i - 1].t);
    return -1.0;
  };
  const double ta = crossing(s_a), tb = crossing(s_b);
  const double speed = ta >= 0 && tb > ta ? (s_b - s_a) / (tb - ta) : 0;
  double runout = 0, vmax = 0;
  for (const Sample& q : series) {
    runout = std::max(runout, q.front);
    vmax = std::max(vmax, q.volume);
  }
  for (size_t i = 0; i < series.size(); i += std::max<size_t>(1, series.size() / 20))
    std::printf("    t %6.2f s: front s %7.2f m, V %.3f\n", series[i].t, series[i].front, series[i].volume);
  std::printf("  %s: front at s %g m at t %.3f s, at %g m at t %.3f s: %.3f m/s (S %.3f); V %.3f (%.3f at the end); runout %.2f m\n",
              label.c_str(), s_a, ta, s_b, tb, speed, speed / bare, vmax, series.back().volume, runout);
  return {{{"run", run}, {"label", label}, {"t_a", ta}, {"t_b", tb}, {"front_speed_m_s", speed}, {"S", speed / bare},
           {"V", vmax}, {"V_end", series.back().volume}, {"gain", speed / bare * vmax}, {"runout_m", runout},
           {"t_end", series.back().t}, {"series_t_front_V", [&] {
             json a = json::array();
             for (const Sample& q : series) a.push_back({q.t, q.front, q.volume});
             return a;
           }()}}};
}

// A finished run's run-out figures: the export's runout product, without GDAL (the GPU machine's
// pack has none), written to RUN/runout.json.
Rows runout_case(Params& p) {
  const std::string run = p.str("run", "");
  const double cell = p.num("cell", 0), threshold = p.num("threshold", 0);
  p.str("device", "cpu");
  p.check_all_used("runout");
  if (run.empty()) throw std::invalid_argument("runout: --run DIR (a run folder with snapshots/) is required");
  double used = 0;
  const post::Runout r =
      post::runout_of_run(run, cell, threshold > 0 ? std::optional<double>(threshold) : std::nullopt, &used);
  post::write_text(run + "/runout.json", post::runout_json(r, used));
  if (!r.released) return {{{"run", run}, {"threshold_m", used}, {"released", false}}};
  const post::RunoutFront last = r.series.empty() ? post::RunoutFront{} : r.series.back();
  return {{{"run", run}, {"threshold_m", used}, {"extent_m2", r.extent_area}, {"reach_m", r.reach_length},
           {"reach_angle_deg", r.reach_angle_deg}, {"last_toe_m", r.stop_length}, {"last_angle_deg", r.stop_angle_deg},
           {"last_area_m2", r.stop_area}, {"last_max_depth_m", r.stop_max_depth}, {"centre_travel_m", r.centre_travel},
           {"last_mean_speed_m_s", last.mean_speed}}};
}

struct Case {
  const char* name;
  std::function<Rows(Params&)> run;
  const char* help;
};
const std::vector<Case>& all_cases() {
  static const std::vector<Case> c = {
      {"channel", channel_case,
       "plane Poiseuille flow: law (bingham|herschel-bulkley|newtonian), n, tau_y, K, pair_mean "
       "(harmonic|geometric|arithmetic), walls (own|extrapolated), renormalise, cells (10,20), mu_max (100), "
       "h_over_dp (0: sqrt 2), t_end (3)"},
      {"bagnold", bagnold_case,
       "mu(I) layer on 25 degrees: rows (10), alpha (0.02), t_end (6), mu_i (true), wall_velocity (extrapolated), "
       "shear_modulus (Pa, 0: automatic), cfl (0: 0.2), velocity_gradient (kernel|corrected)"},
      {"sliding", sliding_case, "sliding layer: rows (2,4,8,16), wall_velocity (own,extrapolated), H (0.02)"},
      {"collapse", collapse_case,
       "granular column collapse: model (mohr-coulomb|elastoplastic|mu-i), aspect (0.5,2), rows (20), deposit "
       "(false), late (8), and for elastoplastic / mu-i: alpha (0.1), shear_modulus, wall_velocity, glass_beads, "
       "velocity_gradient"},
      {"step-collapse", step_collapse_case, "step collapse onto an erodible bed: rows (20), phi_bed (30,10)"},
      {"louvain", louvain_case, "Louvain erosional dam break: rows (bed rows, 6), h_over_dp (0: sqrt 2)"},
      {"pore-dambreak", pore_dambreak_case, "two-layer pore-pressure dam break: rows (bed rows, 6), form (thesis|storage|off: 3.16), laplacian (naive|brookshaw), t_end (1), every (0.05)"},
      {"flume", flume_case, "a finished USGS flume run: run (folder), label, s_a (60), s_b (70), bare_speed (9.8 m/s), source (6 m3)"},
      {"hydrostatic-wall-force", wall_force_case, "settled tank's wall pair force: steps (20000)"},
      {"bench-products", bench_products_case, "export and render timings: particles (150000), keep (DIR), no_vdb"},
      {"runout", runout_case, "a finished run's run-out figures (RUN/runout.json): run (DIR), cell (0: the run's), threshold (0: automatic)"},
  };
  return c;
}
// Every case also takes device (cpu|cuda) and profile (false) where it runs the solver.

// A table of a run's rows: one column per key, in the order the rows give them.
void print_table(const std::string& title, const Rows& rows) {
  if (rows.empty()) return;
  std::vector<std::string> cols;
  for (const json& r : rows)
    for (const auto& [k, v] : r.items())
      if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  auto cell = [](const json& v) {
    char buf[64];
    if (v.is_number_float()) std::snprintf(buf, sizeof buf, "%.5g", v.get<double>());
    else if (v.is_number()) std::snprintf(buf, sizeof buf, "%lld", v.get<long long>());
    else if (v.is_boolean()) std::snprintf(buf, sizeof buf, "%s", v.get<bool>() ? "yes" : "no");
    else if (v.is_string()) return v.get<std::string>();
    else return std::string("-");
    return std::string(buf);
  };
  std::vector<size_t> w(cols.size());
  for (size_t c = 0; c < cols.size(); ++c) {
    w[c] = cols[c].size();
    for (const json& r : rows) w[c] = std::max(w[c], r.contains(cols[c]) ? cell(r[cols[c]]).size() : 1);
  }
  std::printf("\n%s\n", title.c_str());
  for (size_t c = 0; c < cols.size(); ++c) std::printf("%s%*s", c ? "  " : "  ", int(w[c]), cols[c].c_str());
  std::printf("\n");
  for (const json& r : rows) {
    for (size_t c = 0; c < cols.size(); ++c)
      std::printf("  %*s", int(w[c]), r.contains(cols[c]) ? cell(r[cols[c]]).c_str() : "-");
    std::printf("\n");
  }
  std::fflush(stdout);
}

void usage(FILE* f) {
  std::fprintf(f,
               "sekiryu_measure: measurement runner (not a test; tools/measure/README.md)\n"
               "  sekiryu_measure CASE [--KEY VALUE | --KEY=VALUE ...] [--json FILE]\n"
               "  sekiryu_measure --sweep FILE.yaml [--only NAME[,NAME]] [--KEY VALUE ...] [--json FILE]\n"
               "  sekiryu_measure --list\n"
               "Lists are comma-separated (--cells 10,20,40). Every solver case takes --device cpu|cuda and\n"
               "--profile true. A sweep file: runs: [{name: ..., case: ..., KEY: VALUE or [V, ...]}, ...];\n"
               "keys given with --sweep (--device cuda, --rows 40,80) override the file's in every run that\n"
               "takes them (an error if none does).\n\nCases:\n");
  for (const Case& c : all_cases()) std::fprintf(f, "  %-24s %s\n", c.name, c.help);
}

const Case& find_case(const std::string& name) {
  for (const Case& c : all_cases())
    if (name == c.name) return c;
  throw std::invalid_argument("unknown case '" + name + "' (sekiryu_measure --list)");
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsSequence()) {
    std::string s;
    for (size_t i = 0; i < n.size(); ++i) {
      if (i) s += ',';
      s += n[i].as<std::string>();
    }
    return s;
  }
  return n.as<std::string>();
}

struct Run {
  std::string name, case_name;
  Params params;
};

std::vector<Run> read_sweep(const std::string& path) {
  const YAML::Node root = YAML::LoadFile(path);
  if (!root["runs"] || !root["runs"].IsSequence()) throw std::invalid_argument(path + ": needs a 'runs' list");
  std::vector<Run> runs;
  for (const YAML::Node& r : root["runs"]) {
    Run run;
    for (const auto& kv : r) {
      const std::string k = kv.first.as<std::string>();
      if (k == "name") run.name = kv.second.as<std::string>();
      else if (k == "case") run.case_name = kv.second.as<std::string>();
      else run.params.set(k, scalar_text(kv.second));
    }
    if (run.case_name.empty()) throw std::invalid_argument(path + ": a run without 'case'");
    if (run.name.empty()) run.name = run.case_name + "-" + std::to_string(runs.size() + 1);
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      usage(args.empty() ? stderr : stdout);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--list") {
      for (const Case& c : all_cases()) std::printf("%s\n", c.name);
      return 0;
    }
    std::string json_path, sweep;
    std::vector<std::string> only;
    std::vector<Run> runs;
    Run cli;
    size_t i = 0;
    if (args[0].rfind("--", 0) != 0) cli.case_name = args[i++];
    for (; i < args.size(); ++i) {
      std::string k = args[i], v;
      if (k.rfind("--", 0) != 0) throw std::invalid_argument("expected --KEY, got '" + k + "'");
      k = k.substr(2);
      if (const size_t eq = k.find('='); eq != std::string::npos) {
        v = k.substr(eq + 1);
        k = k.substr(0, eq);
      } else {
        if (i + 1 >= args.size()) throw std::invalid_argument("--" + k + " needs a value");
        v = args[++i];
      }
      if (k == "json") json_path = v;
      else if (k == "sweep") sweep = v;
      else if (k == "only") { std::stringstream ss(v); for (std::string t; std::getline(ss, t, ',');) only.push_back(t); }
      else cli.params.set(k, v);
    }
    if (!sweep.empty()) {
      if (!cli.case_name.empty()) throw std::invalid_argument("give a case or --sweep, not both");
      for (Run& r : read_sweep(sweep)) {
        if (!only.empty() && std::find(only.begin(), only.end(), r.name) == only.end()) continue;
        for (const auto& [k, v] : cli.params.items()) r.params.set(k, v, true);  // the command line's keys win
        runs.push_back(std::move(r));
      }
      if (runs.empty()) throw std::invalid_argument(sweep + ": no run selected");
    } else {
      if (cli.case_name.empty()) throw std::invalid_argument("no case given (sekiryu_measure --help)");
      cli.name = cli.case_name;
      runs.push_back(std::move(cli));
    }
    std::set<std::string> overrides_used;
    json doc = {{"tool", "sekiryu_measure"}, {"sweep", sweep}, {"cuda_device", cuda_device_name()}, {"runs", json::array()}};
    for (Run& r : runs) {
      const Case& c = find_case(r.case_name);
      std::printf("== %s (%s)\n", r.name.c_str(), r.case_name.c_str());
      std::fflush(stdout);
      const json params = r.params.to_json();
      const auto t0 = std::chrono::steady_clock::now();
      const Rows rows = c.run(r.params);
      for (const auto& [k, v] : cli.params.items())
        if (r.params.used(k)) overrides_used.insert(k);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      print_table(r.name + " (" + r.case_name + ", " + std::to_string(int(std::lround(wall))) + " s wall)", rows);
      doc["runs"].push_back({{"name", r.name}, {"case", r.case_name}, {"params", params}, {"wall_s", wall}, {"rows", rows}});
      if (!json_path.empty()) std::ofstream(json_path) << doc.dump(2) << "\n";  // after every run: a long sweep keeps its part
    }
    for (const auto& [k, v] : cli.params.items())
      if (!sweep.empty() && !overrides_used.count(k)) {
        std::fprintf(stderr, "sekiryu_measure: --%s: no run of the sweep takes it\n", k.c_str());
        return 1;
      }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sekiryu_measure: %s\n", e.what());
    return 1;
  }
}
