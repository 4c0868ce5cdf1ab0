#pragma once
// Reading YAML scene text field by field: every reader reports "file:line: key: problem" so a
// user can fix a scene without reading the code. Shared by the scene reader (scene_yaml.cpp)
// and the schema (scene_schema.cpp). Private to libsim.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sekiryu/sim/scene.h"

namespace sekiryu::scene_io {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::string num(double v) {  // shortest text that round-trips
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// A node as the user wrote it (flow style), to quote it back in messages.
inline std::string text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsMap()) return "{...}";
  if (!n.IsSequence()) return "";
  std::string s;
  for (const auto& e : n) s += (s.empty() ? "" : ", ") + text(e);
  return "[" + s + "]";
}
inline std::string show(const YAML::Node& n) { return n.IsNull() ? "nothing" : "'" + text(n) + "'"; }

inline int line_of(const YAML::Node& n, int fallback) {
  return n.IsDefined() && !n.Mark().is_null() ? n.Mark().line + 1 : fallback;
}

// A value at a full dotted key; knows how to complain about itself.
struct Field {
  std::string_view file;
  std::string key;   // e.g. "boundaries[2].layers"; empty for the document itself
  YAML::Node node;   // undefined when the key is absent
  int line;          // of the key or list entry, or of the enclosing mapping when absent
  bool present() const { return node.IsDefined(); }
  std::string where() const { return std::string(file) + ":" + std::to_string(line); }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(where() + ": " + (key.empty() ? "top level" : key) + ": " + what);
  }
};

// A mapping whose keys are checked against the valid set first, so that a typo is an
// error instead of a silently applied default.
class Map {
 public:
  Map(const Field& f, std::initializer_list<std::string_view> keys) : Map(f, std::vector<std::string_view>(keys)) {}
  Map(const Field& f, const std::vector<std::string_view>& keys) : f_(f) {
    if (!f.present() || f.node.IsNull()) return;  // section omitted: all defaults
    if (!f.node.IsMap()) f.fail("expected a mapping of keys, got " + show(f.node));
    std::vector<std::string> seen;
    for (const auto& kv : f.node) {
      const std::string k = text(kv.first);
      const Field kf = at(k, kv.first, line_of(kv.first, f.line));
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string valid;
        for (auto v : keys) valid += (valid.empty() ? "" : ", ") + std::string(v);
        kf.fail("unknown key '" + k + "'; valid keys" + (f.key.empty() ? "" : " of " + f.key) +
                ": " + valid);
      }
      // yaml-cpp keeps duplicates and lookups see only the first one.
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) kf.fail("duplicate key '" + k + "'");
      seen.push_back(k);
    }
  }
  // Lines come from the key: yaml-cpp marks an empty value at the token after it.
  Field operator[](std::string_view k) const {
    if (f_.present() && f_.node.IsMap())
      for (const auto& kv : f_.node)
        if (text(kv.first) == k) return at(k, kv.second, line_of(kv.first, f_.line));
    return at(k, YAML::Node(YAML::NodeType::Undefined), f_.line);
  }
  Field need(std::string_view k) const {
    Field r = (*this)[k];
    if (!r.present()) r.fail("required key is missing");
    return r;
  }

 private:
  Field at(std::string_view k, const YAML::Node& n, int line) const {
    return {f_.file, f_.key.empty() ? std::string(k) : f_.key + "." + std::string(k), n, line};
  }
  Field f_;
};

inline std::vector<Field> items(const Field& f) {
  std::vector<Field> out;
  if (!f.present() || f.node.IsNull()) return out;
  if (!f.node.IsSequence()) f.fail("expected a list, got " + show(f.node));
  for (const auto& e : f.node) {
    const std::string key = f.key + "[" + std::to_string(out.size()) + "]";
    // An empty entry has no useful mark (yaml-cpp puts it at the next token).
    if (e.IsNull()) f.fail(key + " is empty; expected a mapping of keys");
    out.push_back({f.file, key, e, line_of(e, f.line)});
  }
  return out;
}

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool has(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string str() const {
    if (hi == kInf) return (lo_open ? "> " : ">= ") + num(lo);
    return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
};
inline constexpr Range kPositive{.lo = 0, .lo_open = true};
inline constexpr Range kNonNegative{.lo = 0};
inline constexpr Range kFraction{.lo = 0, .hi = 1, .lo_open = true};  // (0, 1]

// Own number parsing: yaml-cpp's as<int>() reads "010" as octal and accepts ".inf".
template <class T>
inline bool parse(const YAML::Node& n, T& v) {
  if (!n.IsScalar()) return false;
  std::string_view s = n.Scalar();
  if (s.size() > 1 && s[0] == '+' && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))
    s.remove_prefix(1);  // from_chars rejects a leading '+'
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return false;
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(v);
  return true;
}

template <class T>
inline void read_number(const Field& f, T& out, Range r, const char* kind) {
  if (!f.present()) return;
  T v{};
  if (!parse(f.node, v)) f.fail(std::string("expected ") + kind + ", got " + show(f.node));
  if (!r.has(static_cast<double>(v))) f.fail(text(f.node) + " is out of range; allowed: " + r.str());
  out = v;
}
inline void read(const Field& f, double& out, Range r = {}) { read_number(f, out, r, "a number"); }
inline void read(const Field& f, int& out, Range r) { read_number(f, out, r, "an integer"); }

inline void read(const Field& f, bool& out) {
  if (!f.present()) return;
  const std::string s = f.node.IsScalar() ? f.node.Scalar() : "";
  if (s == "true" || s == "True" || s == "TRUE") out = true;
  else if (s == "false" || s == "False" || s == "FALSE") out = false;
  else f.fail("expected true or false, got " + show(f.node));
}

inline void read(const Field& f, std::string& out) {
  if (!f.present()) return;
  if (!f.node.IsScalar() || f.node.Scalar().empty())
    f.fail("expected a non-empty string, got " + show(f.node));
  out = f.node.Scalar();
}

// A name (of the scene, a gauge, a material, ...): a string of at most kMaxNameLength
// characters; the message quotes only its start.
inline void check_name_length(const Field& f, const std::string& name) {
  if (name.size() > kMaxNameLength)
    f.fail("a name of " + std::to_string(name.size()) + " characters ('" + name.substr(0, 32) + "...'), more than the limit of " +
           std::to_string(kMaxNameLength));
}
inline void read_name(const Field& f, std::string& out) {
  read(f, out);
  check_name_length(f, out);
}

// In 2-D (x-z plane) [x, z] is accepted and y is stored as 0. A position's y is ignored so
// that a 3-D scene can be reused; a vector's y must be 0, because dropping e.g. a gravity
// written along -y would silently change the physics.
enum class Y { ignored, must_be_zero };
inline void read(const Field& f, Vec3d& out, int dim, Y y) {
  if (!f.present()) return;
  std::vector<double> v;
  bool ok = f.node.IsSequence();
  if (ok)
    for (const auto& e : f.node) ok = parse(e, v.emplace_back()) && ok;
  if (!ok || !(v.size() == 3 || (dim == 2 && v.size() == 2)))
    f.fail(std::string(dim == 2 ? "expected a list of 2 numbers [x, z] or 3 numbers [x, y, z]"
                                : "expected a list of 3 numbers [x, y, z]") +
           ", got " + show(f.node));
  if (v.size() == 2) v.insert(v.begin() + 1, 0.0);
  if (dim == 2 && y == Y::must_be_zero && v[1] != 0.0)
    f.fail("in 2-D the model is the x-z plane, so y must be 0, got " + show(f.node));
  out = {v[0], dim == 2 ? 0.0 : v[1], v[2]};
}

template <class T>
struct Name {
  std::string_view name;
  T value;
};
inline constexpr Name<KernelKind> kKernels[] = {{"wendland", KernelKind::wendland}, {"cubic", KernelKind::cubic}};
inline constexpr Name<ViscosityKind> kViscosities[] = {{"artificial", ViscosityKind::artificial},
                                                {"laminar", ViscosityKind::laminar},
                                                {"laminar_sps", ViscosityKind::laminar_sps}};
inline constexpr Name<PairMean> kPairMeans[] = {{"harmonic", PairMean::harmonic},
                                         {"geometric", PairMean::geometric},
                                         {"arithmetic", PairMean::arithmetic}};
inline constexpr Name<WallVelocity> kWallVelocities[] = {{"own", WallVelocity::own},
                                                  {"extrapolated", WallVelocity::extrapolated}};
inline constexpr Name<Activity> kActivities[] = {{"auto", Activity::automatic}, {"on", Activity::on}, {"off", Activity::off}};
inline constexpr Name<WallPressure> kWallPressures[] = {{"dbc", WallPressure::dbc},
                                                 {"extrapolated", WallPressure::extrapolated}};
inline constexpr Name<DensityDiffusionKind> kDiffusions[] = {{"none", DensityDiffusionKind::none},
                                                      {"molteni", DensityDiffusionKind::molteni},
                                                      {"fourtakas", DensityDiffusionKind::fourtakas}};
inline constexpr Name<IntegratorKind> kIntegrators[] = {{"symplectic", IntegratorKind::symplectic},
                                                 {"verlet", IntegratorKind::verlet}};
inline constexpr Name<BoxFill> kFills[] = {{"surface", BoxFill::surface}, {"solid", BoxFill::solid}};
inline constexpr Name<bool BoxFaces::*> kFaces[] = {{"xmin", &BoxFaces::xmin}, {"xmax", &BoxFaces::xmax},
                                             {"ymin", &BoxFaces::ymin}, {"ymax", &BoxFaces::ymax},
                                             {"zmin", &BoxFaces::zmin}, {"zmax", &BoxFaces::zmax}};
inline constexpr Name<VelocityGradient> kVelocityGradients[] = {{"kernel", VelocityGradient::kernel},
                                                        {"corrected", VelocityGradient::corrected}};
inline constexpr Name<PoreForm> kPoreForms[] = {{"off", PoreForm::off}, {"thesis", PoreForm::thesis},
                                           {"storage", PoreForm::storage}};
inline constexpr Name<PoreStart> kPoreStarts[] = {{"static", PoreStart::static_share}, {"zero", PoreStart::zero},
                                               {"drained", PoreStart::drained}};
inline constexpr Name<PoreLaplacian> kPoreLaplacians[] = {{"naive", PoreLaplacian::naive},
                                                     {"brookshaw", PoreLaplacian::brookshaw}};
inline constexpr Name<RheologyKind> kRheologies[] = {{"newtonian", RheologyKind::newtonian},
                                              {"bingham", RheologyKind::bingham},
                                              {"cross", RheologyKind::cross},
                                              {"herschel_bulkley", RheologyKind::herschel_bulkley},
                                              {"hbp", RheologyKind::hbp},
                                              {"elastoplastic", RheologyKind::elastoplastic}};
inline constexpr Name<YieldKind> kYields[] = {{"constant", YieldKind::constant},
                                       {"mohr_coulomb", YieldKind::mohr_coulomb},
                                       {"drucker_prager", YieldKind::drucker_prager}};
inline constexpr Name<GaugeKind> kGaugeKinds[] = {{"point", GaugeKind::point},
                                              {"wall", GaugeKind::wall},
                                              {"section", GaugeKind::section}};
inline constexpr Name<int> kAxes[] = {{"x", 0}, {"y", 1}, {"z", 2}};
// Domain faces (DomainFace order), named as boxes' faces; `all` stands for the six.
inline constexpr Name<int> kDomainFaces[] = {{"xmin", 0}, {"xmax", 1}, {"ymin", 2}, {"ymax", 3},
                                             {"zmin", 4}, {"zmax", 5}, {"all", 6}};

template <class T, std::size_t N>
T pick(const Field& f, const YAML::Node& n, const Name<T> (&names)[N]) {
  if (n.IsScalar())
    for (const auto& e : names)
      if (n.Scalar() == e.name) return e.value;
  std::string valid;
  for (const auto& e : names) valid += (valid.empty() ? "" : ", ") + std::string(e.name);
  f.fail("unknown name " + show(n) + "; valid names: " + valid);
}
template <class T, std::size_t N>
inline void read(const Field& f, T& out, const Name<T> (&names)[N]) {
  if (f.present()) out = pick(f, f.node, names);
}
template <class T, std::size_t N>
std::vector<T> read_names(const Field& f, const Name<T> (&names)[N]) {
  if (!f.node.IsSequence()) f.fail("expected a list of names, got " + show(f.node));
  std::vector<T> out;
  for (const auto& e : f.node) out.push_back(pick(f, e, names));
  return out;
}

// min < max on the axes in use (x and z in 2-D).
inline void read_box(const Map& m, Vec3d& min, Vec3d& max, int dim) {
  const Field fmin = m.need("min");  // separate statements: argument order is unspecified
  const Field fmax = m.need("max");
  read(fmin, min, dim, Y::ignored);
  read(fmax, max, dim, Y::ignored);
  for (int k = 0; k < 3; ++k)
    if (!(dim == 2 && k == 1) && !(component(min, k) < component(max, k)))
      fmax.fail(std::string(1, "xyz"[k]) + " = " + num(component(max, k)) + " must be greater than min " +
                "xyz"[k] + " = " + num(component(min, k)) + " (got " + show(fmax.node) + ")");
}

}  // namespace sekiryu::scene_io
