#pragma once
// The scene schema: each key once, with its type, unit, range, default and meaning. The reader
// (scene_yaml.cpp) checks keys and reads values through it, the writer (scene_write.cpp) writes
// any SceneConfig from it, and docs/scene.md's key tables are generated from it. Defaults are
// the initializers of scene.h's structs, read off a default-constructed one. Private to libsim.
#include <string>
#include <string_view>
#include <vector>

#include "yaml_fields.h"

namespace sekiryu::scene_io {

template <class S>
struct Key {
  std::string_view name;
  std::string_view type;     // as the docs name it: number, int, bool, string, name, vector, ...
  std::string_view unit;     // "—": none
  Range range{};             // numbers: what the reader accepts
  std::string_view cond;     // docs: conditions beyond the range (other keys, names)
  std::string_view meaning;
  std::string_view dflt;     // docs: a default that is not a value ("the first material"); empty: S{}'s
  std::string_view note;     // docs: after the default value, e.g. "(automatic)"
  bool required = false;
  // Reads the key into its section; null: the section's own code reads it (cross-key rules).
  void (*read)(const Field&, S&, const Key&, int dimension) = nullptr;
  // The value as YAML text; empty: not written (an optional key that is absent).
  std::string (*value)(const S&) = nullptr;
  std::string (*names)() = nullptr;  // name keys: the valid names, for the docs
  // Whether the key is written for this S (null: always): keys the reader refuses unless another
  // key asks for them (mu(I) parameters without phi_2, elastoplastic keys on a viscous law).
  bool (*applies)(const S&) = nullptr;
};

const std::vector<Key<SceneConfig>>& top_keys();   // top level: scalars and the sections
const std::vector<Key<SceneConfig>>& time_keys();
const std::vector<Key<KernelConfig>>& kernel_keys();
const std::vector<Key<EosConfig>>& eos_keys();
const std::vector<Key<ViscosityConfig>>& viscosity_keys();
const std::vector<Key<WallsConfig>>& walls_keys();
const std::vector<Key<PoreWaterConfig>>& pore_water_keys();
const std::vector<Key<DensityDiffusionConfig>>& density_diffusion_keys();
const std::vector<Key<IntegratorConfig>>& integrator_keys();
const std::vector<Key<NeighbourConfig>>& neighbours_keys();
const std::vector<Key<DomainConfig>>& domain_keys();
const std::vector<Key<OutputConfig>>& output_keys();
const std::vector<Key<Georef>>& georef_keys();
const std::vector<Key<FluidBox>>& fluid_keys();
const std::vector<Key<BoundaryBox>>& boundary_keys();
const std::vector<Key<Motion>>& motion_keys();
const std::vector<Key<Material>>& material_keys();
const std::vector<Key<GaugeConfig>>& gauge_keys();
const std::vector<Key<Inlet>>& inlet_keys();

template <class S>
std::vector<std::string_view> key_names(const std::vector<Key<S>>& keys) {
  std::vector<std::string_view> v;
  for (const Key<S>& k : keys) v.push_back(k.name);
  return v;
}

// Reads every key that has a reader, in table order (a required one must be there).
template <class S>
void read_keys(const Map& m, const std::vector<Key<S>>& keys, S& s, int dimension) {
  for (const Key<S>& k : keys) {
    if (!k.read) continue;
    const Field f = k.required ? m.need(k.name) : m[k.name];
    k.read(f, s, k, dimension);
  }
}

template <class T, std::size_t N>
const char* name_in(const Name<T> (&names)[N], T v) {
  for (const auto& e : names)
    if (e.value == v) return e.name.data();
  return "unknown";
}

// A string as a single-quoted YAML scalar (any text reads back unchanged).
std::string yaml_quote(const std::string& s);
std::string vec_text(const Vec3d& v);
std::string xy_text(const Vec3d& v);  // [x, y]

}  // namespace sekiryu::scene_io
