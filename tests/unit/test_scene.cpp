#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <string>

#include "sekiryu/sim/scene.h"

namespace sekiryu {
namespace {

// Lines 1-4: the smallest valid scene; error tests append from line 5 on.
const std::string kMinimal =
    "dp: 0.01\n"
    "time: {end: 1}\n"
    "fluid:\n"
    "  - {min: [0, 0, 0], max: [1, 1, 1]}\n";

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "mem.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return {};
}

// Every error must let the user find the spot: file:line, key and what they wrote.
void expect_error(const std::string& yaml, std::initializer_list<std::string> parts) {
  const std::string msg = error_of(yaml);
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

TEST(Scene, FullSceneParses) {
  const SceneConfig s = parse_scene(R"(name: dambreak-3d
dimension: 3
dp: 0.0085
gravity: [0, 0.5, -9.81]
time:
  end: 1.5
kernel:
  type: cubic
  h_over_dp: 1.3
eos:
  rho0: 1025
  gamma: 7.5
  c0: 40
  zeta: 10
  h_ref: 0.3
viscosity:
  model: laminar_sps
  alpha: 0.02
  nu: 1e-6
  cs: 0.1
  ci: 0.005
  boundary: false
  pair_mean: arithmetic
density_diffusion:
  model: molteni
  delta: 0.2
integrator:
  scheme: verlet
  verlet_ns: 50
  cfl: 0.25
  viscous_dt_coef: 0.1
  dt_fixed: 1.0e-5
  dt_min: 1e-10
domain:
  min: [-0.1, -0.1, -0.1]
  max: [1.7, 0.77, 1]
  periodic: [x, y]
output:
  every: 0.05
  vtk: false
fluid:
  - min: [0, 0, 0]
    max: [0.4, 0.67, 0.3]
    velocity: [1, 0, 0]
    hydrostatic: false
boundaries:
  - min: [0, 0, 0]
    max: [1.6, 0.67, 0.4]
    fill: surface
    faces: [xmin, xmax, ymin, ymax, zmin]
    layers: 2
  - min: [0.5, 0, 0]
    max: [0.52, 0.67, 0.4]
    fill: solid
    motion: gate
motions:
  - name: gate
    velocity: [0, 0, 1.5]
    start: 0.1
    end: 2
)",
                                    "full.yaml");
  EXPECT_EQ(s.file, "full.yaml");
  EXPECT_EQ(s.name, "dambreak-3d");
  EXPECT_EQ(s.dimension, 3);
  EXPECT_DOUBLE_EQ(s.dp, 0.0085);
  EXPECT_DOUBLE_EQ(s.gravity.y, 0.5);
  EXPECT_DOUBLE_EQ(s.gravity.z, -9.81);
  EXPECT_DOUBLE_EQ(s.t_end, 1.5);
  EXPECT_EQ(s.kernel.kind, KernelKind::cubic);
  EXPECT_DOUBLE_EQ(s.kernel.h_over_dp, 1.3);
  EXPECT_DOUBLE_EQ(s.eos.rho0, 1025);
  EXPECT_DOUBLE_EQ(s.eos.gamma, 7.5);
  EXPECT_DOUBLE_EQ(s.eos.c0, 40);
  EXPECT_DOUBLE_EQ(s.eos.zeta, 10);
  EXPECT_DOUBLE_EQ(s.eos.h_ref, 0.3);
  EXPECT_EQ(s.viscosity.kind, ViscosityKind::laminar_sps);
  EXPECT_DOUBLE_EQ(s.viscosity.alpha, 0.02);
  EXPECT_DOUBLE_EQ(s.viscosity.nu, 1e-6);
  EXPECT_DOUBLE_EQ(s.viscosity.cs, 0.1);
  EXPECT_DOUBLE_EQ(s.viscosity.ci, 0.005);
  EXPECT_FALSE(s.viscosity.boundary);
  EXPECT_EQ(s.viscosity.pair_mean, PairMean::arithmetic);
  EXPECT_EQ(s.density_diffusion.kind, DensityDiffusionKind::molteni);
  EXPECT_DOUBLE_EQ(s.density_diffusion.delta, 0.2);
  EXPECT_EQ(s.integrator.kind, IntegratorKind::verlet);
  EXPECT_EQ(s.integrator.verlet_ns, 50);
  EXPECT_DOUBLE_EQ(s.integrator.cfl, 0.25);
  EXPECT_DOUBLE_EQ(s.integrator.viscous_dt_coef, 0.1);
  EXPECT_DOUBLE_EQ(s.integrator.dt_fixed, 1e-5);
  EXPECT_DOUBLE_EQ(s.integrator.dt_min, 1e-10);
  ASSERT_TRUE(s.domain.min && s.domain.max);
  EXPECT_DOUBLE_EQ(s.domain.min->x, -0.1);
  EXPECT_DOUBLE_EQ(s.domain.max->y, 0.77);
  EXPECT_TRUE(s.domain.periodic[0] && s.domain.periodic[1] && !s.domain.periodic[2]);
  EXPECT_DOUBLE_EQ(s.output.every, 0.05);
  EXPECT_FALSE(s.output.vtk);

  ASSERT_EQ(s.fluid.size(), 1u);
  EXPECT_DOUBLE_EQ(s.fluid[0].max.y, 0.67);
  EXPECT_DOUBLE_EQ(s.fluid[0].velocity.x, 1);
  EXPECT_FALSE(s.fluid[0].hydrostatic);
  EXPECT_EQ(s.fluid[0].line, "full.yaml:42");

  ASSERT_EQ(s.boundaries.size(), 2u);
  const BoundaryBox& tank = s.boundaries[0];
  EXPECT_EQ(tank.fill, BoxFill::surface);
  EXPECT_TRUE(tank.faces.xmin && tank.faces.xmax && tank.faces.ymin && tank.faces.ymax && tank.faces.zmin);
  EXPECT_FALSE(tank.faces.zmax);
  EXPECT_EQ(tank.layers, 2);
  EXPECT_TRUE(tank.motion.empty());
  EXPECT_EQ(tank.line, "full.yaml:47");
  const BoundaryBox& gate = s.boundaries[1];
  EXPECT_EQ(gate.fill, BoxFill::solid);
  EXPECT_TRUE(gate.faces.zmax);  // default: all six
  EXPECT_EQ(gate.layers, 1);
  EXPECT_EQ(gate.motion, "gate");
  EXPECT_EQ(gate.line, "full.yaml:52");

  ASSERT_EQ(s.motions.size(), 1u);
  EXPECT_EQ(s.motions[0].name, "gate");
  EXPECT_DOUBLE_EQ(s.motions[0].velocity.z, 1.5);
  EXPECT_DOUBLE_EQ(s.motions[0].t_start, 0.1);
  EXPECT_DOUBLE_EQ(s.motions[0].t_end, 2);
}

TEST(Scene, DefaultsApplyWhenSectionsOmitted) {
  const SceneConfig s = parse_scene(kMinimal, "min.yaml");
  const SceneConfig d;
  EXPECT_EQ(s.name, d.name);
  EXPECT_EQ(s.dimension, 3);
  EXPECT_DOUBLE_EQ(s.dp, 0.01);
  EXPECT_DOUBLE_EQ(s.t_end, 1);
  EXPECT_DOUBLE_EQ(s.gravity.z, -9.81);
  EXPECT_EQ(s.kernel.kind, d.kernel.kind);
  EXPECT_EQ(s.kernel.h_over_dp, d.kernel.h_over_dp);
  EXPECT_EQ(s.eos.rho0, d.eos.rho0);
  EXPECT_EQ(s.eos.gamma, d.eos.gamma);
  EXPECT_EQ(s.eos.c0, d.eos.c0);
  EXPECT_EQ(s.eos.zeta, d.eos.zeta);
  EXPECT_EQ(s.eos.h_ref, d.eos.h_ref);
  EXPECT_EQ(s.viscosity.kind, d.viscosity.kind);
  EXPECT_EQ(s.viscosity.alpha, d.viscosity.alpha);
  EXPECT_EQ(s.viscosity.nu, d.viscosity.nu);
  EXPECT_EQ(s.viscosity.boundary, d.viscosity.boundary);
  EXPECT_EQ(s.viscosity.pair_mean, PairMean::harmonic);
  EXPECT_EQ(s.viscosity.wall_velocity, WallVelocity::own);
  EXPECT_FALSE(s.viscosity.renormalise);
  EXPECT_EQ(s.density_diffusion.kind, d.density_diffusion.kind);
  EXPECT_EQ(s.density_diffusion.delta, d.density_diffusion.delta);
  EXPECT_EQ(s.integrator.kind, d.integrator.kind);
  EXPECT_EQ(s.integrator.verlet_ns, d.integrator.verlet_ns);
  EXPECT_EQ(s.integrator.cfl, d.integrator.cfl);
  EXPECT_EQ(s.integrator.viscous_dt_coef, d.integrator.viscous_dt_coef);
  EXPECT_EQ(s.integrator.dt_fixed, d.integrator.dt_fixed);
  EXPECT_EQ(s.integrator.dt_min, d.integrator.dt_min);
  EXPECT_FALSE(s.domain.min || s.domain.max);
  EXPECT_FALSE(s.domain.periodic[0] || s.domain.periodic[1] || s.domain.periodic[2]);
  EXPECT_EQ(s.output.every, d.output.every);
  EXPECT_EQ(s.output.vtk, d.output.vtk);
  ASSERT_EQ(s.fluid.size(), 1u);
  EXPECT_EQ(s.fluid[0].velocity.x, 0);
  EXPECT_TRUE(s.fluid[0].hydrostatic);
  EXPECT_EQ(s.fluid[0].line, "min.yaml:4");
  EXPECT_TRUE(s.boundaries.empty());
  EXPECT_TRUE(s.motions.empty());

  // An empty section is the same as an omitted one.
  EXPECT_EQ(parse_scene(kMinimal + "kernel:\n", "m").kernel.kind, d.kernel.kind);
}

TEST(Scene, TwoDimensionalUsesXZPlane) {
  const SceneConfig s = parse_scene(
      "dimension: 2\ndp: 0.01\ntime: {end: 1}\ngravity: [0, -9.81]\n"
      "fluid:\n  - {min: [0, 0], max: [1, 0.5], velocity: [2, 0, 0]}\n"
      "boundaries:\n  - {min: [0, 5, 0], max: [2, 5, 1]}\n",  // y ignored, even min.y == max.y
      "m");
  EXPECT_DOUBLE_EQ(s.gravity.x, 0);
  EXPECT_DOUBLE_EQ(s.gravity.z, -9.81);
  EXPECT_DOUBLE_EQ(s.fluid[0].max.z, 0.5);
  EXPECT_DOUBLE_EQ(s.fluid[0].velocity.x, 2);
  EXPECT_DOUBLE_EQ(s.boundaries[0].min.y, 0);
  expect_error("dimension: 2\n" + kMinimal + "gravity: [0, -9.81, 0]\n",
               {"mem.yaml:6:", "gravity", "y must be 0", "'[0, -9.81, 0]'"});
  expect_error("dimension: 2\n" + kMinimal + "domain:\n  periodic: [x, y]\n",
               {"mem.yaml:7:", "domain.periodic", "y cannot be periodic"});
}

// Outflow faces by name (or all of them), the terrain test, and a periodic axis' faces refused.
TEST(Scene, OutflowFacesAndTerrainOutflow) {
  const SceneConfig s = parse_scene(kMinimal + "domain:\n  outflow: [xmax, zmin]\n  terrain_outflow: true\n", "m");
  EXPECT_EQ(s.domain.outflow, (std::array<bool, 6>{false, true, false, false, true, false}));
  EXPECT_TRUE(s.domain.terrain_outflow);
  EXPECT_TRUE(s.domain.any_outflow());
  const SceneConfig all = parse_scene(kMinimal + "domain:\n  outflow: [all]\n", "m");
  EXPECT_EQ(all.domain.outflow, (std::array<bool, 6>{true, true, true, true, true, true}));
  EXPECT_FALSE(all.domain.terrain_outflow);
  EXPECT_FALSE(parse_scene(kMinimal, "m").domain.any_outflow());
  // `all` with a periodic axis: the other axes' faces.
  const SceneConfig per = parse_scene(kMinimal + "domain:\n  periodic: [y]\n  outflow: [all]\n", "m");
  EXPECT_EQ(per.domain.outflow, (std::array<bool, 6>{true, true, false, false, true, true}));
  expect_error(kMinimal + "domain:\n  outflow: [xmax, top]\n", {"mem.yaml:6:", "domain.outflow", "top"});
  expect_error(kMinimal + "domain:\n  periodic: [x]\n  outflow: [xmin]\n",
               {"mem.yaml:7:", "domain.outflow", "axis x is periodic"});
  expect_error(kMinimal + "domain:\n  terrain_outflow: maybe\n", {"mem.yaml:6:", "domain.terrain_outflow"});
}

// Names become file names and HDF5 attributes: a 50 MB scene name used to pass the reader and
// leave an empty snapshots/ folder. Over 255 characters is refused, quoting only the name's start.
TEST(SceneErrors, NamesLongerThanTheLimitAreRefused) {
  const std::string at_limit(kMaxNameLength, 'a'), over(kMaxNameLength + 45, 'b');
  EXPECT_EQ(parse_scene(kMinimal + "name: " + at_limit + "\n", "mem.yaml").name, at_limit);
  const std::string msg = error_of(kMinimal + "name: " + over + "\n");
  EXPECT_EQ(msg, "mem.yaml:5: name: a name of 300 characters ('" + std::string(32, 'b') +
                     "...'), more than the limit of 255");
  expect_error(kMinimal + "gauges:\n  - {name: " + over + ", type: point, position: [0, 0, 0]}\n",
               {"mem.yaml:6:", "gauges[0].name", "300 characters"});
  expect_error("materials:\n  - {name: " + over + ", rheology: newtonian, rho0: 1000, mu: 1}\n" + kMinimal,
               {"mem.yaml:2:", "materials[0].name", "300 characters"});
  expect_error(kMinimal + "motions:\n  - {name: " + over + ", velocity: [1, 0, 0]}\n",
               {"mem.yaml:6:", "motions[0].name", "300 characters"});
}

// A gauge list is bounded before it is read (100,000), and its names are checked for
// uniqueness in linear time: 700,000 gauges were still parsing after 60 s (each name was
// compared with every earlier one). A list at the limit now parses in seconds.
TEST(SceneErrors, GaugeListIsBoundedAndReadInLinearTime) {
  std::string over = kMinimal + "gauges: [";
  for (size_t k = 0; k <= kMaxGauges; ++k) over += "{}, ";
  over += "{}]\n";
  expect_error(over, {"mem.yaml:5: gauges: 100002 gauges, more than the limit of 100000"});
  // Names of 200 characters that differ only at their end: comparing each with every earlier
  // one took 67 s for this list, its reading takes a few.
  std::string full = kMinimal + "gauges:\n";
  const std::string prefix(200, 'g');
  for (size_t k = 0; k < kMaxGauges; ++k)
    full += "  - {name: " + prefix + std::to_string(k) + ", type: point, position: [0.5, 0.5, 0.5]}\n";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(parse_scene(full, "mem.yaml").gauges.size(), kMaxGauges);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  %zu gauges parsed in %.2f s\n", kMaxGauges, s);
  EXPECT_LT(s, 30.0);
  expect_error(kMinimal + "gauges:\n  - {name: a, type: point, position: [0, 0, 0]}\n"
               "  - {name: b, type: point, position: [0, 0, 0]}\n  - {name: a, type: point, position: [0, 0, 0]}\n",
               {"mem.yaml:8:", "gauges[2].name", "duplicate gauge name 'a', already used by gauges[0]"});
}

TEST(SceneErrors, MissingFile) {
  try {
    load_scene("/nonexistent/dir/scene.yaml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.yaml"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, YamlSyntax) {
  expect_error(kMinimal + "output:\n  every: : 1\n", {"mem.yaml:6:", "YAML syntax error", "every: : 1"});
  expect_error(kMinimal + "gravity: [0, 0, -9.81\n", {"mem.yaml:", "YAML syntax error", "sequence"});
}

TEST(SceneErrors, UnknownKeyListsValidKeys) {
  expect_error(kMinimal + "integrator:\n  cfll: 0.2\n",
               {"mem.yaml:6:", "integrator.cfll", "unknown key 'cfll'", "scheme, verlet_ns, cfl,"});
  expect_error(kMinimal + "dt: 1\n", {"mem.yaml:5:", "unknown key 'dt'", "dp, gravity, time"});
  expect_error(kMinimal + "boundaries:\n  - {min: [0, 0, 0], max: [1, 1, 1], layer: 2}\n",
               {"mem.yaml:6:", "boundaries[0].layer", "layers, motion"});
  expect_error(kMinimal + "dp: 0.02\n", {"mem.yaml:5:", "dp", "duplicate key 'dp'"});
}

TEST(SceneErrors, WrongType) {
  expect_error(kMinimal + "integrator:\n  cfl: abc\n",
               {"mem.yaml:6:", "integrator.cfl", "expected a number, got 'abc'"});
  expect_error(kMinimal + "gravity: [0, -9.81]\n",
               {"mem.yaml:5:", "gravity", "expected a list of 3 numbers", "'[0, -9.81]'"});
  expect_error(kMinimal + "gravity: [0, x, 1]\n", {"mem.yaml:5:", "gravity", "'[0, x, 1]'"});
  expect_error(kMinimal + "output:\n  vtk: yes\n",
               {"mem.yaml:6:", "output.vtk", "expected true or false, got 'yes'"});
  expect_error(kMinimal + "integrator:\n  verlet_ns: 2.5\n",
               {"mem.yaml:6:", "integrator.verlet_ns", "expected an integer, got '2.5'"});
  expect_error(kMinimal + "kernel: wendland\n", {"mem.yaml:5:", "kernel", "expected a mapping", "'wendland'"});
  expect_error("dp: 0.01\ntime:\n  end:\n", {"mem.yaml:3:", "time.end", "expected a number, got nothing"});
}

TEST(SceneErrors, OutOfRangeStatesAllowedRange) {
  expect_error(kMinimal + "integrator:\n  cfl: 1.5\n",
               {"mem.yaml:6:", "integrator.cfl", "1.5 is out of range", "(0, 1]"});
  expect_error(kMinimal + "boundaries:\n"
                   "  - {min: [0, 0, 0], max: [1, 1, 1]}\n"
                   "  - {min: [0, 0, 0], max: [1, 1, 1]}\n"
                   "  - {min: [0, 0, 0], max: [1, 1, 1], layers: 11}\n",
               {"mem.yaml:8:", "boundaries[2].layers", "11 is out of range", "[1, 10]"});
  expect_error("dp: -1\ntime: {end: 1}\n", {"mem.yaml:1:", "dp", "-1", "> 0"});
  expect_error(kMinimal + "kernel: {h_over_dp: 0.3}\n",
               {"mem.yaml:5:", "kernel.h_over_dp", "0.3", "0 (default) or [0.5, 4]"});
  expect_error(kMinimal + "eos: {gamma: 0.5}\n", {"mem.yaml:5:", "eos.gamma", "0.5", ">= 1"});
  expect_error(kMinimal + "viscosity:\n  model: laminar\n  nu: 0\n",
               {"mem.yaml:7:", "viscosity.nu", "'laminar'", "> 0"});
  expect_error(kMinimal + "motions:\n  - {name: m, start: 2, end: 1}\n",
               {"mem.yaml:6:", "motions[0].end", "must be greater than start = 2"});
}

TEST(SceneErrors, UnknownEnumListsValidNames) {
  expect_error(kMinimal + "kernel:\n  type: gauss\n",
               {"mem.yaml:6:", "kernel.type", "'gauss'", "wendland, cubic"});
  expect_error(kMinimal + "viscosity: {pair_mean: mean}\n",
               {"mem.yaml:5:", "viscosity.pair_mean", "'mean'", "harmonic, geometric, arithmetic"});
  expect_error(kMinimal + "viscosity: {wall_velocity: mirror}\n",
               {"mem.yaml:5:", "viscosity.wall_velocity", "'mirror'", "own, extrapolated"});
  expect_error(kMinimal + "boundaries:\n  - {min: [0, 0, 0], max: [1, 1, 1], faces: [xmin, top]}\n",
               {"mem.yaml:6:", "boundaries[0].faces", "'top'", "xmin, xmax, ymin, ymax, zmin, zmax"});
}

TEST(SceneErrors, MissingRequiredKey) {
  expect_error("time: {end: 1}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"mem.yaml:1:", "dp", "required key is missing"});
  expect_error("dp: 0.01\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"mem.yaml:1:", "time.end", "required key is missing"});
  expect_error("dp: 0.01\ntime: {end: 1}\n", {"mem.yaml:1:", "fluid", "required key is missing"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid: []\n", {"mem.yaml:3:", "fluid", "at least one", "'[]'"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid:\n  - {min: [0, 0, 0]}\n",
               {"mem.yaml:4:", "fluid[0].max", "required key is missing"});
  expect_error("", {"mem.yaml:1:", "dp", "required key is missing"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid:\n  - {velocity: [0, 0, 0]}\n",
               {"mem.yaml:4:", "fluid[0].min", "required key is missing"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid:\n  -\n", {"mem.yaml:3:", "fluid[0] is empty"});
}

TEST(SceneErrors, BoxMinNotBelowMax) {
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid:\n  - min: [0.4, 0, 0]\n    max: [0.1, 1, 1]\n",
               {"mem.yaml:5:", "fluid[0].max", "'[0.1, 1, 1]'", "x = 0.1 must be greater than min x = 0.4 (got"});
  expect_error(kMinimal + "domain:\n  min: [0, 0, 1]\n  max: [1, 1, 1]\n",
               {"mem.yaml:7:", "domain.max", "z = 1 must be greater than min z = 1"});
  expect_error(kMinimal + "domain:\n  min: [0, 0, 0]\n", {"mem.yaml:6:", "domain.min", "given together"});
}

TEST(SceneErrors, BoundaryMotionNotDefined) {
  expect_error(kMinimal + "motions:\n  - {name: gate}\n"
                          "boundaries:\n  - {min: [0, 0, 0], max: [1, 1, 1], motion: gat}\n",
               {"mem.yaml:8:", "boundaries[0].motion", "'gat'", "defined: gate"});
}

TEST(SceneErrors, DuplicateMotionName) {
  expect_error(kMinimal + "motions:\n  - name: gate\n  - name: gate\n",
               {"mem.yaml:7:", "motions[1].name", "duplicate motion name 'gate'", "motions[0]"});
}

TEST(SceneErrors, DimensionNotTwoOrThree) {
  expect_error(kMinimal + "dimension: 4\n", {"mem.yaml:5:", "dimension", "4 is out of range", "[2, 3]"});
  expect_error(kMinimal + "dimension: 2.5\n", {"mem.yaml:5:", "dimension", "expected an integer, got '2.5'"});
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {

const std::string kMaterials =
    "materials:\n"
    "  - name: debris\n"
    "    rho0: 1800\n"
    "    rheology: hbp\n"
    "    mu: 0.5\n"
    "    yield: mohr_coulomb\n"
    "    phi: 30\n"
    "  - name: bed\n"
    "    rheology: bingham\n"
    "    tau_y: 50\n"
    "    erodible: true\n"
    "    porosity: 0.4\n"
    "    water_content: 0.3\n";

TEST(SceneMaterials, ParseAndResolveBoxMaterial) {
  const SceneConfig s = parse_scene(
      "dp: 0.01\ntime: {end: 1}\n" + kMaterials +
          "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1], material: bed}\n  - {min: [2, 0, 0], max: [3, 1, 1]}\n",
      "mem.yaml");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].rheology, RheologyKind::hbp);
  EXPECT_EQ(s.materials[0].yield, YieldKind::mohr_coulomb);
  EXPECT_DOUBLE_EQ(s.materials[0].phi, 30.0);
  EXPECT_TRUE(s.materials[1].erodible);
  EXPECT_EQ(s.fluid[0].material_index, 1);
  EXPECT_EQ(s.fluid[1].material_index, 0);
  EXPECT_TRUE(s.has_erodible());
}

TEST(SceneMaterials, BadMaterialsNameKeyAndValue) {
  const std::string base = "dp: 0.01\ntime: {end: 1}\n";
  const std::string box = "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1], material: mud}\n";
  expect_error(base + kMaterials + box, {"mem.yaml:", "fluid[0].material", "unknown material 'mud'", "debris, bed"});
  expect_error(base + box, {"fluid[0].material", "no materials are defined"});
  expect_error(base + "materials:\n  - {name: a, porosity: 0.2, water_content: 0.3, rheology: bingham, tau_y: 1}\n" +
                   "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].water_content", "exceeds porosity"});
  expect_error(base + "materials:\n  - {name: a, erodible: true}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].erodible", "yield-stress rheology"});
  expect_error(base + "materials:\n  - {name: a, rheology: plastic}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].rheology", "unknown name 'plastic'", "hbp"});
  expect_error(base + "viscosity: {model: laminar_sps, nu: 1e-6}\nmaterials:\n  - {name: a}\n" +
                   "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"viscosity.model", "laminar_sps cannot be combined with materials"});
  expect_error(base + "materials:\n  - {name: a, phi: 95, rheology: bingham, tau_y: 1}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].phi", "95 is out of range"});
  expect_error(base + "materials:\n  - {name: a, deposit_speed: 0.1}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].deposit_speed", "yield-stress rheology"});
  expect_error(base + "materials:\n  - {name: a, rheology: bingham, tau_y: 1, deposit_speed: -1}\nfluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n",
               {"materials[0].deposit_speed", "-1"});
}

}  // namespace
}  // namespace sekiryu

namespace sekiryu {
namespace {
TEST(Scene, ElastoplasticAndWallPressureParse) {
  const std::string box = "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n";
  const SceneConfig s = parse_scene("dp: 0.01\ntime: {end: 1}\nwalls: {pressure: extrapolated}\nmaterials:\n  - {name: sand, rho0: 2600, "
                                    "rheology: elastoplastic, yield: mohr_coulomb, phi: 30, shear_modulus: 2e5}\n" + box, "e.yaml");
  EXPECT_EQ(s.walls.pressure, WallPressure::extrapolated);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].rheology, RheologyKind::elastoplastic);
  EXPECT_DOUBLE_EQ(s.materials[0].shear_modulus, 2e5);
  EXPECT_TRUE(s.has_elastoplastic());
  EXPECT_EQ(s.materials[0].phi_2, 0.0);  // mu(I) off unless asked for
  EXPECT_EQ(s.materials[0].velocity_gradient, VelocityGradient::kernel);
  const SceneConfig c = parse_scene("dp: 0.01\ntime: {end: 1}\nmaterials:\n  - {name: sand, rheology: elastoplastic, "
                                    "yield: mohr_coulomb, phi: 30, velocity_gradient: corrected}\n" + box, "c.yaml");
  EXPECT_EQ(c.materials[0].velocity_gradient, VelocityGradient::corrected);
  const SceneConfig mi = parse_scene("dp: 0.01\ntime: {end: 1}\nmaterials:\n  - {name: beads, rho0: 1500, rheology: elastoplastic, "
                                     "yield: mohr_coulomb, phi: 20.9, phi_2: 32.76, i0: 0.279, grain_diameter: 5e-4, "
                                     "grain_density: 2450}\n" + box, "mi.yaml");
  EXPECT_DOUBLE_EQ(mi.materials[0].phi_2, 32.76);
  EXPECT_DOUBLE_EQ(mi.materials[0].i0, 0.279);
  EXPECT_DOUBLE_EQ(mi.materials[0].grain_diameter, 5e-4);
  EXPECT_DOUBLE_EQ(mi.materials[0].grain_density, 2450);
}

TEST(Scene, ElastoplasticBadInput) {
  const std::string base = "dp: 0.01\ntime: {end: 1}\n";
  const std::string box = "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n";
  const std::string ep = "rheology: elastoplastic, yield: mohr_coulomb, phi: 30";
  expect_error(base + "materials:\n  - {name: a, " + ep + ", erodible: true}\n" + box,
               {"materials[0].erodible", "elastoplastic material carries its own stress"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", deposit_speed: 0.1}\n" + box,
               {"materials[0].deposit_speed", "comes to rest by itself"});
  expect_error(base + "materials:\n  - {name: a, rheology: bingham, tau_y: 1, velocity_gradient: corrected}\n" + box,
               {"materials[0].velocity_gradient", "elastoplastic only"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", velocity_gradient: exact}\n" + box,
               {"materials[0].velocity_gradient", "exact", "kernel, corrected"});
  expect_error(base + "materials:\n  - {name: a, rheology: elastoplastic}\n" + box,
               {"materials[0].tau_y", "elastoplastic needs a yield stress"});
  expect_error(base + "materials:\n  - {name: a, rheology: bingham, tau_y: 1, shear_modulus: 1e5}\n" + box,
               {"materials[0].shear_modulus", "elastoplastic only"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", shear_modulus: -3}\n" + box,
               {"materials[0].shear_modulus", "-3"});
  // mu(I): phi_2 above phi, a grain size, on an elastoplastic pressure yield only.
  expect_error(base + "materials:\n  - {name: a, " + ep + ", phi_2: 25, grain_diameter: 1e-3}\n" + box,
               {"materials[0].phi_2", "25", "must exceed phi = 30"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", phi_2: 40}\n" + box,
               {"materials[0].phi_2", "grain_diameter > 0"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", phi_2: 40, grain_diameter: 0}\n" + box,
               {"materials[0].grain_diameter", "grain_diameter > 0"});
  expect_error(base + "materials:\n  - {name: a, rheology: bingham, yield: mohr_coulomb, phi: 30, phi_2: 40, "
                      "grain_diameter: 1e-3}\n" + box,
               {"materials[0].phi_2", "rheology: elastoplastic"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", i0: 0.3}\n" + box, {"materials[0].i0", "needs phi_2"});
  expect_error(base + "materials:\n  - {name: a, " + ep + ", phi_2: 40, grain_diameter: 1e-3, i0: 0}\n" + box,
               {"materials[0].i0", "0"});
  expect_error(base + "walls: {pressure: mirrored}\n" + box, {"walls.pressure", "unknown name 'mirrored'", "dbc, extrapolated"});
  expect_error(base + "walls: {friction: 0.3}\n" + box, {"walls", "friction"});
}

// viscosity.implicit: the keys parse, and the combinations the solve cannot take are refused
// naming the key and why.
TEST(Scene, ImplicitViscosityKeysAndRefusals) {
  const std::string mat = "materials:\n  - {name: a, rheology: bingham, tau_y: 1}\n";
  const std::string box = "fluid:\n  - {min: [0, 0, 0], max: [1, 1, 1]}\n";
  const std::string base = "dp: 0.01\ntime: {end: 1}\n";
  const SceneConfig s = parse_scene(base + mat + box +
                                        "viscosity: {model: laminar, implicit: true, implicit_cap_coef: 20, "
                                        "implicit_tolerance: 1e-6, implicit_max_iterations: 50}\n",
                                    "i.yaml");
  EXPECT_TRUE(s.viscosity.implicit);
  EXPECT_DOUBLE_EQ(s.viscosity.implicit_cap_coef, 20.0);
  EXPECT_DOUBLE_EQ(s.viscosity.implicit_tolerance, 1e-6);
  EXPECT_EQ(s.viscosity.implicit_max_iterations, 50);
  expect_error(base + box + "viscosity: {implicit: true}\n", {"viscosity.implicit", "needs materials"});
  expect_error(base + mat + box + "viscosity: {implicit: true}\nintegrator: {scheme: verlet}\n",
               {"viscosity.implicit", "symplectic"});
  expect_error(base + mat + box + "viscosity: {implicit: true, renormalise: true}\n",
               {"viscosity.implicit", "renormalise"});
  expect_error(base + mat + box + "viscosity: {implicit: true, implicit_max_iterations: 0}\n",
               {"viscosity.implicit_max_iterations", "0"});
}

TEST(Scene, WallVelocityParses) {
  const SceneConfig s = parse_scene(kMinimal + "viscosity: {model: laminar, wall_velocity: extrapolated, renormalise: true}\n", "w.yaml");
  EXPECT_EQ(s.viscosity.wall_velocity, WallVelocity::extrapolated);
  EXPECT_TRUE(s.viscosity.renormalise);
}
// Inlets (docs/scene.md, "inlets"): every key checked with its line.
TEST(Scene, InletsParseAndRefuseBadInput) {
  const std::string base = "dp: 0.01\ntime: {end: 1}\ninlets:\n";  // lines 1-3
  const SceneConfig s = parse_scene(base +
                                        "  - name: upper\n"
                                        "    from: [0, 1]\n"
                                        "    to: [0, 3]\n"
                                        "    direction: [1, 0.1]\n"
                                        "    speed: 2.5\n"
                                        "    hydrograph: [[0, 0], [10, 40], [60, 0]]\n",
                                    "mem.yaml");
  ASSERT_EQ(s.inlets.size(), 1u);  // an inlet-fed scene needs no fluid box
  const Inlet& in = s.inlets[0];
  EXPECT_EQ(in.name, "upper");
  EXPECT_EQ(in.from.y, 1.0);
  EXPECT_EQ(in.to.y, 3.0);
  EXPECT_EQ(in.direction.y, 0.1);
  EXPECT_EQ(in.speed, 2.5);
  ASSERT_EQ(in.hydrograph.size(), 3u);
  EXPECT_EQ(in.hydrograph[1][1], 40.0);
  // It reads back through the writer.
  const SceneConfig r = parse_scene(write_scene(s), "written.yaml");
  ASSERT_EQ(r.inlets.size(), 1u);
  EXPECT_EQ(r.inlets[0].hydrograph, in.hydrograph);
  EXPECT_EQ(r.inlets[0].direction.x, 1.0);

  const std::string one = "  - name: a\n    from: [0, 1]\n    to: [0, 3]\n";  // lines 4-6
  expect_error(base + one + "    hydrograph: [[0, 1], [5, 2], [5, 3]]\n", {"mem.yaml:7:", "inlets[0].hydrograph[2]", "does not follow"});
  expect_error(base + one + "    hydrograph: [[0, -1]]\n", {"inlets[0].hydrograph[0]", "negative"});
  expect_error(base + one + "    hydrograph: [[0, 1, 2]]\n", {"inlets[0].hydrograph[0]", "[t, Q]"});
  expect_error(base + one, {"inlets[0].hydrograph", "required"});
  expect_error(base + one + "    hydrograph: [[0, 1]]\n    speed: 0\n", {"mem.yaml:8:", "inlets[0].speed", "out of range"});
  expect_error(base + one + "    hydrograph: [[0, 1]]\n    direction: [0, 2]\n", {"inlets[0].direction", "along the section"});
  expect_error(base + one + "    hydrograph: [[0, 1]]\n    material: mud\n", {"inlets[0].material", "no materials"});
  expect_error(base + "  - name: a\n    from: [0, 1]\n    to: [0, 1]\n    hydrograph: [[0, 1]]\n", {"mem.yaml:6:", "inlets[0].to", "no width"});
  expect_error(base + "  - name: a\n    from: [0, 1, 2]\n", {"inlets[0].from", "[x, y]"});
  expect_error(base + one + "    hydrograph: [[0, 1]]\n" + one + "    hydrograph: [[0, 1]]\n", {"inlets[1].name", "duplicate"});
  expect_error("dimension: 2\n" + base + "  - name: a\n    from: [0.5, 0]\n    to: [0.7, 0]\n    hydrograph: [[0, 1]]\n",
               {"inlets[0].to", "2-D"});
}

}  // namespace
TEST(Scene, PorePressureParsesAndRefusesBadInput) {
  const std::string base = "dp: 0.01\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [0.1, 0.1, 0.1]}]\n"
                           "pore_water: {laplacian: brookshaw, max_substeps: 5}\nmaterials:\n";  // lines 1-5
  const std::string bed = "  - name: bed\n    rho0: 1800\n    rheology: hbp\n    yield: mohr_coulomb\n    phi: 35\n"
                          "    porosity: 0.4\n    water_content: 0.25\n";  // lines 6-12
  const SceneConfig s = parse_scene(base + bed + "    pore_pressure: storage\n    permeability: 1e-11\n    pore_fluid_viscosity: 2e-3\n",
                                    "mem.yaml");
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].pore_pressure, PoreForm::storage);
  EXPECT_EQ(s.materials[0].permeability, 1e-11);
  EXPECT_EQ(s.materials[0].pore_fluid_viscosity, 2e-3);
  EXPECT_EQ(s.pore_water.laplacian, PoreLaplacian::brookshaw);
  EXPECT_EQ(s.pore_water.max_substeps, 5);
  const SceneConfig z = parse_scene(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-6\n    pore_pressure_start: zero\n",
                                    "mem.yaml");
  EXPECT_EQ(z.materials[0].pore_pressure_start, PoreStart::zero);
  EXPECT_EQ(parse_scene(write_scene(z), "written.yaml").materials[0].pore_pressure_start, PoreStart::zero);
  const std::string head = "dp: 0.01\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [0.1, 0.1, 0.1]}]\nmaterials:\n";
  const SceneConfig dr = parse_scene(head + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-6\n    pore_pressure_start: drained\n"
                                     "pore_water:\n  relax_max_iterations: 5000\n  relax_tolerance: 1e-4\n", "mem.yaml");
  EXPECT_EQ(dr.materials[0].pore_pressure_start, PoreStart::drained);
  EXPECT_EQ(dr.pore_water.relax_max_iterations, 5000);
  EXPECT_EQ(dr.pore_water.relax_tolerance, 1e-4);
  const SceneConfig dr2 = parse_scene(write_scene(dr), "written.yaml");
  EXPECT_EQ(dr2.materials[0].pore_pressure_start, PoreStart::drained);
  EXPECT_EQ(dr2.pore_water.relax_max_iterations, 5000);
  const SceneConfig r = parse_scene(write_scene(s), "written.yaml");  // every key reads back
  EXPECT_EQ(r.materials[0].pore_pressure, PoreForm::storage);
  EXPECT_EQ(r.materials[0].permeability, 1e-11);
  EXPECT_EQ(r.pore_water.laplacian, PoreLaplacian::brookshaw);

  expect_error(base + bed + "    pore_pressure: thesis\n", {"mem.yaml:13:", "materials[0].pore_pressure", "hydraulic_conductivity"});
  expect_error(base + bed + "    pore_pressure: wet\n", {"materials[0].pore_pressure", "thesis"});
  expect_error(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n    permeability: 1e-11\n",
               {"materials[0].permeability", "not both"});
  expect_error(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n    pore_fluid_viscosity: 1e-3\n",
               {"materials[0].pore_fluid_viscosity", "needs permeability"});
  expect_error(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n    saturated: true\n",
               {"materials[0].saturated", "replaces"});
  expect_error(base + bed + "    hydraulic_conductivity: 1e-5\n", {"mem.yaml:13:", "materials[0].hydraulic_conductivity", "needs pore_pressure"});
  expect_error(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: -1\n", {"materials[0].hydraulic_conductivity", "out of range"});
  expect_error(base + "  - name: w\n    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n",
               {"materials[0].pore_pressure", "not newtonian"});
  expect_error(base + "  - name: b\n    rheology: bingham\n    tau_y: 10\n    porosity: 0.4\n    water_content: 0.2\n"
                      "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n",
               {"materials[0].pore_pressure", "mohr_coulomb"});
  expect_error(base + "  - name: b\n    rheology: hbp\n    yield: mohr_coulomb\n    phi: 30\n    pore_pressure: thesis\n"
                      "    hydraulic_conductivity: 1e-5\n",
               {"materials[0].pore_pressure", "porosity > 0"});
  expect_error(base + "  - name: b\n    rheology: hbp\n    yield: mohr_coulomb\n    phi: 30\n    porosity: 0.4\n    pore_pressure: thesis\n"
                      "    hydraulic_conductivity: 1e-5\n",
               {"materials[0].pore_pressure", "water_content > 0"});
  expect_error(base + "  - name: b\n    rho0: 950\n    rheology: hbp\n    yield: mohr_coulomb\n    phi: 30\n    porosity: 0.4\n"
                      "    water_content: 0.2\n    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n",
               {"materials[0]", "must be below rho0 = 950"});
  expect_error(base + bed + "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-5\n    pore_pressure_start: wet\n",
               {"materials[0].pore_pressure_start", "zero"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [0.1, 0.1, 0.1]}]\npore_water: {laplacian: exact}\n",
               {"pore_water.laplacian", "naive"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [0.1, 0.1, 0.1]}]\nmaterials:\n" + bed +
                   "    pore_pressure: thesis\n    hydraulic_conductivity: 1e-6\npore_water: {relax_tolerance: 0.5}\n",
               {"pore_water.relax_tolerance", "0.5"});
  expect_error("dp: 0.01\ntime: {end: 1}\nfluid: [{min: [0, 0, 0], max: [0.1, 0.1, 0.1]}]\npore_water: {laplacian: naive}\n",
               {"mem.yaml:4:", "pore_water", "no material"});

}

}  // namespace sekiryu
