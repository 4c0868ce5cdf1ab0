#include "sekiryu/sim/run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <stdexcept>

#include "sekiryu/sim/snapshot_io.h"
#include "../engine/inflow.h"

namespace sekiryu {

std::vector<OutflowRow> read_outflow_csv(const std::string& path) {
  std::vector<OutflowRow> rows;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return rows;
  auto fields = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    return f;
  };
  const std::vector<std::string> head = fields(line);
  auto col = [&](const char* n) { return size_t(std::find(head.begin(), head.end(), n) - head.begin()); };
  const size_t ct = col("time_s"), ci = col("id"), cm = col("material"), cr = col("release");
  if (ct == head.size() || ci == head.size() || cm == head.size() || cr == head.size()) return rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields(line);
    if (f.size() != head.size()) continue;
    rows.push_back({std::strtod(f[ct].c_str(), nullptr), uint32_t(std::strtoul(f[ci].c_str(), nullptr, 10)), f[cm], f[cr], line});
  }
  return rows;
}

double next_output_time(double t, double every) {
  const double past = t * (1 + 1e-12);
  double k = std::max(1.0, std::floor(past / every) + 1);
  for (int i = 0; i < 4 && k * every <= past; ++i) ++k;  // floor's rounding: once at most
  return k * every;
}

namespace {

bool holds_snapshots(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir / "snapshots", ec))
    if (e.path().extension() == ".h5") return true;
  return false;
}

// What a run writes in its folder; --overwrite removes these and nothing else (a scene or
// products the user keeps there stay).
void remove_run_outputs(const std::filesystem::path& dir) {
  for (const char* p : {"snapshots", "vtk", "outflow.csv", "inflow.csv", "entrainment.csv"})
    std::filesystem::remove_all(dir / p);
}

}  // namespace

RunResult run_scene(const SceneConfig& scene, const RunOptions& opt, const RunHooks& hooks) {
  namespace fs = std::filesystem;
  auto log = [&](const std::string& s) { if (hooks.log) hooks.log(s); };
  const double t_end = opt.t_end > 0 ? opt.t_end : scene.t_end;
  if (const double n = scene.output.every > 0 ? t_end / scene.output.every + 1 : 2; !(n <= kMaxSnapshots)) {
    char b[200];
    std::snprintf(b, sizeof b, "output.every = %g s writes %.4g snapshots to t = %g s, more than the limit of %.0f",
                  scene.output.every, n, t_end, kMaxSnapshots);
    throw InputError(scene.file + ": " + b + "; raise output.every");
  }
  if (opt.overwrite && !opt.restart.empty())
    throw InputError(opt.out_dir + ": --overwrite and --restart exclude each other (a restart continues the run "
                     "in its folder)");
  if (opt.restart.empty() && !opt.overwrite && holds_snapshots(opt.out_dir))
    throw InputError(opt.out_dir + ": holds the snapshots of an earlier run; give --overwrite to replace it, or "
                     "--restart SNAP to continue it from one of its snapshots");
  const ParticleSet built = build_particles(scene, opt.max_particles);
  ParticleSet resumed;
  SnapshotMeta resumed_meta;
  SceneConfig sc = scene;
  sc.t_end = t_end;  // what the inlets feed, by the end time the run goes to
  // Snapshots name their scene by absolute path, so products can find its georef from anywhere.
  if (!sc.file.empty() && fs::exists(sc.file)) sc.file = fs::absolute(sc.file).lexically_normal().string();
  if (!opt.restart.empty()) {
    resumed = read_snapshot(opt.restart, &resumed_meta);
    // Outflow takes particles out: a checkpoint then holds fewer than the scene builds.
    // Inlets add particles.
    const bool count_ok = !scene.inlets.empty() || (scene.domain.any_outflow() ? resumed.size() <= built.size()
                                                                                : resumed.size() == built.size());
    if (!count_ok || resumed_meta.dp != scene.dp || resumed_meta.scene != scene.name)
      throw InputError(opt.restart + ": snapshot of scene '" + resumed_meta.scene + "' with " +
                       std::to_string(resumed.size()) + " particles at dp " + std::to_string(resumed_meta.dp) +
                       " m does not belong to scene '" + scene.name + "' (" + std::to_string(built.size()) +
                       " particles at dp " + std::to_string(scene.dp) + " m)");
    // Constants and grid from the initial state, so the restarted run is the same run.
    const Derived d0 = derive(scene, built);
    sc.eos.c0 = d0.c0;
    sc.domain.min = d0.domain_min;
    sc.domain.max = d0.domain_max;
  }
  const ParticleSet& initial = opt.restart.empty() ? built : resumed;
  auto engine = make_engine(sc, initial, opt.device);
  if (!opt.restart.empty())
    engine->resume_at(resumed_meta.time, resumed_meta.step, resumed_meta.dt, built.size() ? built.id.back() + 1 : 0);
  const fs::path snapdir = fs::path(opt.out_dir) / "snapshots";
  if (opt.overwrite) remove_run_outputs(opt.out_dir);
  fs::create_directories(snapdir);

  RunResult res;
  res.device = engine->device();
  res.particles = engine->size();
  const auto& d = engine->derived();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %zu particles (%zu fluid, %zu boundary) on %s; dp %g m, h %g m, c0 %.4g m/s, "
                "mass %.4g kg; %d x %d x %d cells; %.1f MB of particle and grid buffers",
                scene.name.c_str(), initial.size(), initial.count(Kind::fluid),
                initial.size() - initial.count(Kind::fluid), device_name(engine->device()), scene.dp,
                d.h, d.c0, d.mass, d.ncell[0], d.ncell[1], d.ncell[2], engine->device_bytes() / 1e6);
  log(buf);
  // The pore-pressure coefficients each material's form gives, and where the cap took over: a
  // user reads here what the diffusion and the undrained response are (docs/pore_pressure.md).
  for (const Material& m : scene.materials) {
    if (m.pore_pressure == PoreForm::off) continue;
    const PoreCoefficients pc = pore_coefficients(scene, d, m);
    std::snprintf(buf, sizeof buf,
                  "pore pressure: %s (%s form, %s Laplacian): k %.3g m/s, D %.3g m2/s, E %.3g Pa%s; diffusion sub-step <= %.3g s",
                  m.name.c_str(), m.pore_pressure == PoreForm::thesis ? "thesis" : "storage",
                  scene.pore_water.laplacian == PoreLaplacian::naive ? "naive" : "brookshaw", pc.conductivity, pc.diffusivity,
                  pc.stiffness, pc.stiffness < pc.form_stiffness ? " (the form's, capped at rho0 c0^2)" : "",
                  pore_diffusion_dt(scene, d));
    log(buf);
  }
  if (const Engine::PoreRelaxReport r = engine->pore_relaxation(); r.sweeps > 0) {
    std::snprintf(buf, sizeof buf,
                  "pore pressure: drained start relaxed in %ld diffusion sweeps (pseudo-time %.4g s; residual %.2g of the largest |p_w|)",
                  r.sweeps, r.pseudo_time, r.residual);
    log(buf);
  }

  int index = 0;
  if (!opt.restart.empty()) {  // continue the numbering of the series the snapshot belongs to
    const std::string stem = fs::path(opt.restart).stem().string();
    if (stem.rfind("snap_", 0) == 0) index = std::atoi(stem.c_str() + 5) + 1;
  }
  // Entrainment series (erodible scenes): bed particles still held, and those that yielded and
  // joined the flow, with their volume.
  std::ofstream entrain;
  const double pvol = std::pow(scene.dp, scene.dimension);
  if (scene.has_erodible()) {
    const fs::path ep = fs::path(opt.out_dir) / "entrainment.csv";
    const bool fresh = opt.restart.empty() || !fs::exists(ep);
    entrain.open(ep, fresh ? std::ios::trunc : std::ios::app);
    if (!entrain) throw std::runtime_error("cannot write " + ep.string());
    if (fresh) entrain << "time_s,held_bed,entrained,entrained_volume_m3,bed_failure,bed_failure_volume_m3\n";
  }
  // Bed failure (released with nothing moving in the support: a bed too steep for its friction)
  // is counted apart from entrainment by the flow, and warned about once.
  bool failure_warned = false;
  auto entrainment = [&](const ParticleSet& p, double t) {
    if (!entrain.is_open()) return;
    size_t held = 0, moved = 0, failed = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      held += p.kind[i] == uint8_t(Kind::bed);
      if (p.kind[i] != uint8_t(Kind::fluid) || !scene.materials[p.material[i]].erodible) continue;
      (p.group[i] == uint8_t(BedRelease::failed) ? failed : moved) += 1;
    }
    entrain << t << ',' << held << ',' << moved << ',' << double(moved) * pvol << ',' << failed << ','
            << double(failed) * pvol << '\n' << std::flush;
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4g s: entrained %zu bed particles (%.4g m3), bed failure %zu (%.4g m3), %zu still held",
                  t, moved, double(moved) * pvol, failed, double(failed) * pvol, held);
    log(line);
    if (failed > 0 && !failure_warned) {
      failure_warned = true;
      log("warning: bed failure: " + std::to_string(failed) + " bed particles were released with nothing moving on "
          "them (an erodible zone steeper than its material's friction holds; `sekiryu prepare` reports such zones). "
          "They are counted apart from entrainment (entrainment.csv, volumes, bed_failure_depth.tif)");
    }
  };
  // Outflow: every particle taken out, once, with where, when and why (outflow.csv), and the
  // running volume per material in the log.
  std::ofstream outflow_csv;
  std::vector<double> left_volume(std::max<size_t>(1, scene.materials.size()), 0.0);
  size_t left_count = 0;
  auto material_name = [&](uint8_t m) { return scene.materials.empty() ? std::string("fluid") : scene.materials[m].name; };
  if (scene.domain.any_outflow()) {
    const fs::path op = fs::path(opt.out_dir) / "outflow.csv";
    // A restart keeps the rows from before its checkpoint (the checkpoint still holds the
    // particles stamped with its own time) and counts them; the run then lists the rest.
    std::vector<OutflowRow> kept;
    if (!opt.restart.empty())
      for (OutflowRow& r : read_outflow_csv(op.string())) {
        if (!(r.time < resumed_meta.time)) continue;
        for (size_t m = 0; m < left_volume.size(); ++m)
          if (material_name(uint8_t(m)) == r.material) left_volume[m] += pvol;
        ++left_count;
        kept.push_back(std::move(r));
      }
    outflow_csv.open(op, std::ios::trunc);
    if (!outflow_csv) throw std::runtime_error("cannot write " + op.string());
    outflow_csv << kOutflowCsvHeader << '\n';
    for (const OutflowRow& r : kept) outflow_csv << r.line << '\n';
    outflow_csv.precision(10);
  }
  auto outflow = [&] {
    if (!outflow_csv.is_open()) return;
    const std::vector<Engine::OutflowEvent> ev = engine->take_outflow();
    for (const Engine::OutflowEvent& e : ev) {
      const double rho0 = scene.materials.empty() ? scene.eos.rho0 : scene.materials[e.material].rho0;
      const bool eroded = !scene.materials.empty() && scene.materials[e.material].erodible && e.kind == uint8_t(Kind::fluid);
      const char* release = !eroded ? "none" : e.group == uint8_t(BedRelease::failed) ? "bed_failure" : "entrained";
      outflow_csv << e.time << ',' << e.id << ',' << material_name(e.material) << ','
                  << (e.kind == uint8_t(Kind::bed) ? "bed" : "fluid") << ',' << release << ',' << e.pos.x << ',' << e.pos.y << ','
                  << e.pos.z << ',' << e.vel.x << ',' << e.vel.y << ',' << e.vel.z << ','
                  << outflow_reason_name(e.reason) << ',' << pvol << ',' << rho0 * pvol << '\n';
      left_volume[e.material] += pvol;
      ++left_count;
    }
    if (!ev.empty()) outflow_csv << std::flush;
  };
  bool outflow_warned = false;
  auto outflow_line = [&](double t) {
    if (left_count == 0) return;
    std::string per;
    for (size_t m = 0; m < left_volume.size(); ++m)
      if (left_volume[m] > 0) {
        char c[96];
        std::snprintf(c, sizeof c, "%s%s %.4g m3", per.empty() ? "" : ", ", material_name(uint8_t(m)).c_str(), left_volume[m]);
        per += c;
      }
    char line[320];
    std::snprintf(line, sizeof line, "t = %.4g s: outflow: %zu particles left the simulation (%s)", t, left_count, per.c_str());
    log(line);
    if (!outflow_warned) {
      outflow_warned = true;
      log("warning: outflow: particles are leaving the simulation (domain.outflow, domain.terrain_outflow); each is in "
          "outflow.csv with where, when and why, and the volume products count them as left_m3");
    }
  };
  // The viscosity cap's share of the motion (yield-stress materials): below yield a capped
  // particle creeps as a fluid of viscosity mu_max, so where most moving particles sit at the
  // cap the run-out is set by a numerical parameter, and the run says so (issue 33).
  bool cap_warned = false;
  auto cap_share = [&](double t) {
    const Engine::CapShare c = engine->viscosity_cap();
    if (c.moving == 0 || t <= 0) return;
    const double share = double(c.capped) / double(c.moving);
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4g s: %zu of %zu moving yield-stress particles (%.0f%%) at the viscosity cap",
                  t, c.capped, c.moving, 100 * share);
    log(line);
    if (share > 0.5 && !cap_warned) {
      cap_warned = true;
      std::string caps;
      for (const Material& mt : scene.materials)
        if (mt.viscoplastic()) {
          char c1[96];
          std::snprintf(c1, sizeof c1, "%s%s %.3g Pa s%s", caps.empty() ? "" : ", ", mt.name.c_str(),
                        viscosity_cap(scene, d, mt), mt.mu_max > 0 ? "" : " (automatic)");
          caps += c1;
        }
      log("warning: the viscosity cap governs the motion: most moving particles flow at mu_max (" + caps +
          "), creeping as a viscous fluid where the material should stand or slide; the run-out then depends "
          "on dp (the automatic cap grows with h). " +
          std::string(scene.viscosity.implicit
                          ? "Raise viscosity.implicit_cap_coef or materials[].mu_max (more iterations), use a finer dp, "
                            "or an elastoplastic material (docs/rheology.md)"
                          : "Use viscosity.implicit: true (a cap far above the explicit one at no time-step cost), a "
                            "finer dp, a higher materials[].mu_max (smaller time steps), or an elastoplastic material "
                            "(docs/rheology.md)"));
    }
  };
  // The implicit viscous step's cost and whether it converged, since the last snapshot.
  bool implicit_warned = false;
  auto implicit_solves = [&](double t) {
    const Engine::ImplicitReport r = engine->implicit_viscosity();
    if (r.solves == 0) return;
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4g s: implicit viscosity: %ld solves, %.1f iterations each (at most %ld), %ld unconverged",
                  t, r.solves, double(r.iterations) / double(r.solves), r.max_iterations, r.unconverged);
    log(line);
    if (r.unconverged > 0 && !implicit_warned) {
      implicit_warned = true;
      log("warning: implicit viscosity: " + std::to_string(r.unconverged) + " of " + std::to_string(r.solves) +
          " solves stopped at viscosity.implicit_max_iterations = " +
          std::to_string(scene.viscosity.implicit_max_iterations) +
          " before viscosity.implicit_tolerance; raise the iterations or lower viscosity.implicit_cap_coef");
    }
  };
  // The cell index and the activity follow the particles: the index's size against a dense grid
  // over the domain, and the share of particles that swept their neighbours in the last step.
  auto cell_line = [&](double t) {
    if (engine->steps() == 0) return;
    const Engine::CellIndexReport c = engine->cell_index();
    char line[240];
    std::snprintf(line, sizeof line, "t = %.4g s: cell index: %zu cells in %zu columns, %.3g MB (a dense grid: %.4g MB, %.2g%%)",
                  t, c.cells, c.columns, double(c.bytes) / 1e6, c.dense_bytes / 1e6, 100.0 * double(c.bytes) / c.dense_bytes);
    log(line);
    if (engine->activity()) {
      const size_t awake = engine->awake(), n = engine->size();
      std::snprintf(line, sizeof line, "t = %.4g s: activity: %zu of %zu particles swept their neighbours (%.3g%%)", t, awake, n,
                    n ? 100.0 * double(awake) / double(n) : 0.0);
      log(line);
    }
  };
  // Inlets: the volume fed across the sections by each snapshot (inflow.csv, the log), beside
  // the hydrographs' own integral, which it follows to the last slab (dp / speed of discharge).
  std::ofstream inflow_csv;
  if (!scene.inlets.empty()) {
    const fs::path ip = fs::path(opt.out_dir) / "inflow.csv";
    const bool fresh = opt.restart.empty() || !fs::exists(ip);
    std::vector<std::string> kept;
    if (!fresh) {  // the rows up to the checkpoint
      std::ifstream in(ip);
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line))
        if (std::strtod(line.c_str(), nullptr) <= resumed_meta.time * (1 + 1e-12)) kept.push_back(line);
    }
    inflow_csv.open(ip, std::ios::trunc);
    if (!inflow_csv) throw std::runtime_error("cannot write " + ip.string());
    inflow_csv << "time_s,fed_m3,hydrograph_m3";
    for (size_t k = 0; k < std::max<size_t>(1, scene.materials.size()); ++k) inflow_csv << ",fed_" << material_name(uint8_t(k)) << "_m3";
    inflow_csv << '\n';
    for (const std::string& l : kept) inflow_csv << l << '\n';
    inflow_csv.precision(10);
  }
  auto inflow = [&](const SnapshotMeta& m) {
    if (!inflow_csv.is_open()) return;
    double fed = 0, planned = 0;
    for (double v : m.inflow) fed += v;
    for (const Inlet& in : scene.inlets) planned += detail::inlet_volume(in, m.time);
    inflow_csv << m.time << ',' << fed << ',' << planned;
    for (size_t k = 0; k < std::max<size_t>(1, scene.materials.size()); ++k) inflow_csv << ',' << (k < m.inflow.size() ? m.inflow[k] : 0.0);
    inflow_csv << '\n' << std::flush;
    if (m.time <= 0) return;
    char line[200];
    const char* unit = scene.dimension == 3 ? "m3" : "m2";
    std::snprintf(line, sizeof line, "t = %.4g s: inflow: %.4g %s fed through %zu inlet%s (hydrograph: %.4g %s)", m.time, fed, unit,
                  scene.inlets.size(), scene.inlets.size() == 1 ? "" : "s", planned, unit);
    log(line);
  };
  auto write = [&](const ParticleSet& p, const SnapshotMeta& m) {
    outflow();
    inflow(m);
    cell_line(m.time);
    outflow_line(m.time);
    entrainment(p, m.time);
    cap_share(m.time);
    implicit_solves(m.time);
    std::snprintf(buf, sizeof buf, "snap_%04d.h5", index);
    const std::string path = (snapdir / buf).string();
    write_snapshot(path, p, m);
    if (hooks.on_snapshot) hooks.on_snapshot(p, m, path, index);
    res.last_snapshot = path;
    ++index;
  };
  if (hooks.on_start) hooks.on_start(opt.restart.empty() ? engine->meta() : resumed_meta);
  if (opt.restart.empty()) write(initial, engine->meta());
  const auto w0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(); };
  const double every = scene.output.every > 0 ? scene.output.every : t_end;
  double next_out = next_output_time(engine->time(), every);
  double next_progress = 0;
  try {
    while (engine->time() < t_end * (1 - 1e-12) && (opt.max_steps == 0 || engine->steps() < opt.max_steps)) {
      engine->step();
      const bool last = engine->time() >= t_end * (1 - 1e-12) ||
                        (opt.max_steps > 0 && engine->steps() >= opt.max_steps);
      if (engine->time() >= next_out * (1 - 1e-12) || last) {
        ParticleSet p;
        engine->download(p);
        write(p, engine->meta());
        next_out = next_output_time(engine->time(), every);
      }
      const double w = wall();
      if (hooks.on_progress && (w >= next_progress || last)) {
        const double rate = engine->time() / std::max(w, 1e-9);
        hooks.on_progress({engine->time(), t_end, engine->dt(), w,
                           rate > 0 ? (t_end - engine->time()) / rate : 0.0, engine->steps(),
                           engine->size()});
        next_progress = w + 1.0;
      }
    }
  } catch (const SimulationError& e) {
    res.ok = false;
    res.error = e.what();
  }
  outflow();  // those taken out since the last snapshot (a stopped run too)
  res.snapshots = index;
  res.steps = engine->steps();
  res.time = engine->time();
  res.wall = wall();
  return res;
}

}  // namespace sekiryu
