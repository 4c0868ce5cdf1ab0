// HDF5 snapshots through the C API: it is present in every HDF5 build, the C++ API is not.
#include "sekiryu/sim/snapshot_io.h"

#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "sekiryu/sim/scene.h"

namespace sekiryu {
namespace {

constexpr const char* kFormat = "sekiryu-snapshot-1";
constexpr const char* kStress = "stress";  // optional dataset: elastoplastic materials only
constexpr const char* kPore = "pore_pressure";  // optional dataset: transported pore pressure only
constexpr const char* kRun = "run";
constexpr const char* kInflow = "inflow_m3";  // optional attribute: the volume fed by the inlets, per material        // optional group: the run's constants (RunConstants)
constexpr size_t kChunkMin = 4096;          // smaller sets: chunk index and filter cost outweigh the gain
constexpr size_t kChunkBytes = 512 * 1024;  // well inside HDF5's default 1 MiB chunk cache for partial reads

// File attributes, one per SnapshotMeta member.
#define SK_META_FIELDS(X) X(time) X(step) X(dt) X(dp) X(h) X(rho0) X(mass) X(dimension) X(scene) X(scene_file)
// Catches most additions to SnapshotMeta that SK_META_FIELDS does not know about yet.
// `run` (RunConstants) is written apart, as the group kRun.
// `inflow` (optional) is the attribute kInflow.
struct MetaMirror { double a; long b; double c, d, e, f, g; int i; std::string s, t; RunConstants r; std::vector<double> v; };
static_assert(sizeof(SnapshotMeta) == sizeof(MetaMirror), "SnapshotMeta changed: update SK_META_FIELDS");

// Errors travel as exceptions; HDF5's own stderr dump would only duplicate them. Restores
// whatever handler the application had installed.
class QuietHdf5 {
 public:
  QuietHdf5() { H5Eget_auto2(H5E_DEFAULT, &func_, &data_); H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;
 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { if (id_ >= 0) close_(id_); }
  operator hid_t() const { return id_; }
  herr_t close() { return close_(std::exchange(id_, -1)); }  // for files: closing flushes, so it can fail
 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The innermost entry of the error stack says what actually went wrong (errno, eof, ...).
std::string h5_detail() {
  std::string s;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
    if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
    return 0;
  }, &s);
  return s.empty() ? s : ": " + s;
}

struct Ctx {
  std::string path;
  bool reading;
  [[noreturn]] void fail(const std::string& what) const {
    if (reading) throw InputError("snapshot '" + path + "': " + what);
    throw std::runtime_error("cannot write snapshot '" + path + "': " + what);
  }
  template <class T> T check(T r, const char* call, std::string_view obj = {}) const {
    if (r < 0) fail(std::string(call) + (obj.empty() ? "" : "('" + std::string(obj) + "')") + " failed" + h5_detail());
    return r;
  }
};

// Memory type and the fixed little-endian type stored in the file.
template <class T> struct H5Of;
template <> struct H5Of<double> { static hid_t mem() { return H5T_NATIVE_DOUBLE; } static hid_t file() { return H5T_IEEE_F64LE; } };
template <> struct H5Of<float> { static hid_t mem() { return H5T_NATIVE_FLOAT; } static hid_t file() { return H5T_IEEE_F32LE; } };
template <> struct H5Of<uint32_t> { static hid_t mem() { return H5T_NATIVE_UINT32; } static hid_t file() { return H5T_STD_U32LE; } };
template <> struct H5Of<uint8_t> { static hid_t mem() { return H5T_NATIVE_UINT8; } static hid_t file() { return H5T_STD_U8LE; } };
template <> struct H5Of<long> { static hid_t mem() { return H5T_NATIVE_LONG; } static hid_t file() { return H5T_STD_I64LE; } };
template <> struct H5Of<int> { static hid_t mem() { return H5T_NATIVE_INT; } static hid_t file() { return H5T_STD_I32LE; } };

void put_attr(const Ctx& c, hid_t obj, const char* name, hid_t ftype, hid_t mtype, const void* buf) {
  Handle space(c.check(H5Screate(H5S_SCALAR), "H5Screate", name), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2", name), H5Aclose);
  c.check(H5Awrite(a, mtype, buf), "H5Awrite", name);
}

void put_string(const Ctx& c, hid_t obj, const char* name, const std::string& s) {
  Handle t(c.check(H5Tcopy(H5T_C_S1), "H5Tcopy", name), H5Tclose);
  c.check(H5Tset_size(t, s.size() + 1), "H5Tset_size", name);  // + 1: a zero size is invalid for ""
  c.check(H5Tset_strpad(t, H5T_STR_NULLTERM), "H5Tset_strpad", name);
  c.check(H5Tset_cset(t, H5T_CSET_UTF8), "H5Tset_cset", name);
  put_attr(c, obj, name, t, t, s.c_str());
}

template <class T> void put_value(const Ctx& c, hid_t obj, const char* name, const T& v) {
  if constexpr (std::is_same_v<T, std::string>) put_string(c, obj, name, v);
  else put_attr(c, obj, name, H5Of<T>::file(), H5Of<T>::mem(), &v);
}

Handle open_scalar_attr(const Ctx& c, hid_t obj, const char* name) {
  if (c.check(H5Aexists(obj, name), "H5Aexists", name) == 0) c.fail(std::string("missing attribute '") + name + "'");
  Handle a(c.check(H5Aopen(obj, name, H5P_DEFAULT), "H5Aopen", name), H5Aclose);
  Handle space(c.check(H5Aget_space(a), "H5Aget_space", name), H5Sclose);
  if (H5Sget_simple_extent_npoints(space) != 1) c.fail(std::string("attribute '") + name + "' is not a single value");
  return a;
}

std::string get_string(const Ctx& c, hid_t obj, const char* name) {
  Handle a = open_scalar_attr(c, obj, name);
  Handle t(c.check(H5Aget_type(a), "H5Aget_type", name), H5Tclose);
  if (H5Tget_class(t) != H5T_STRING) c.fail(std::string("attribute '") + name + "' is not a string");
  if (c.check(H5Tis_variable_str(t), "H5Tis_variable_str", name) > 0) {  // as h5py writes str
    char* s = nullptr;
    c.check(H5Aread(a, t, &s), "H5Aread", name);
    std::string r = s ? s : "";
    H5free_memory(s);
    return r;
  }
  std::string r(H5Tget_size(t), '\0');
  c.check(H5Aread(a, t, r.data()), "H5Aread", name);
  return r.substr(0, r.find('\0'));
}

template <class T> void get_value(const Ctx& c, hid_t obj, const char* name, T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    v = get_string(c, obj, name);
  } else {
    Handle a = open_scalar_attr(c, obj, name);
    c.check(H5Aread(a, H5Of<T>::mem(), &v), "H5Aread", name);
  }
}

template <class T> void put_array(const Ctx& c, hid_t obj, const char* name, const T* v, hsize_t n) {
  Handle space(c.check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple", name), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name, H5Of<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2", name),
           H5Aclose);
  c.check(H5Awrite(a, H5Of<T>::mem(), v), "H5Awrite", name);
}

template <class T> void get_array(const Ctx& c, hid_t obj, const char* name, T* v, hsize_t n) {
  if (c.check(H5Aexists(obj, name), "H5Aexists", name) == 0) c.fail(std::string("missing attribute '") + name + "'");
  Handle a(c.check(H5Aopen(obj, name, H5P_DEFAULT), "H5Aopen", name), H5Aclose);
  Handle space(c.check(H5Aget_space(a), "H5Aget_space", name), H5Sclose);
  if (hsize_t(H5Sget_simple_extent_npoints(space)) != n)
    c.fail(std::string("attribute '") + name + "' does not hold " + std::to_string(n) + " values");
  c.check(H5Aread(a, H5Of<T>::mem(), v), "H5Aread", name);
}

// Text of any length (an attribute holds at most 64 KiB): a dataset of bytes.
void put_text(const Ctx& c, hid_t obj, const char* name, const std::string& text) {
  const hsize_t n = text.size();
  Handle space(c.check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple", name), H5Sclose);
  Handle d(c.check(H5Dcreate2(obj, name, H5T_STD_U8LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Dcreate2", name),
           H5Dclose);
  if (n) c.check(H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), "H5Dwrite", name);
}

std::string get_text(const Ctx& c, hid_t obj, const char* name) {
  if (c.check(H5Lexists(obj, name, H5P_DEFAULT), "H5Lexists", name) == 0) c.fail(std::string("missing dataset '") + name + "'");
  Handle d(c.check(H5Dopen2(obj, name, H5P_DEFAULT), "H5Dopen2", name), H5Dclose);
  Handle space(c.check(H5Dget_space(d), "H5Dget_space", name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) c.fail(std::string("dataset '") + name + "' has no extent");
  std::string r(size_t(n), '\0');
  if (n) c.check(H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()), "H5Dread", name);
  return r;
}

void put_vec3(const Ctx& c, hid_t obj, const char* name, const Vec3d& v) {
  const double a[3] = {v.x, v.y, v.z};
  put_array(c, obj, name, a, 3);
}

Vec3d get_vec3(const Ctx& c, hid_t obj, const char* name) {
  double a[3];
  get_array(c, obj, name, a, 3);
  return {a[0], a[1], a[2]};
}

std::string material_group(size_t k) { return "material_" + std::to_string(k); }

void write_run(const Ctx& c, hid_t file, const RunConstants& r) {
  Handle g(c.check(H5Gcreate2(file, kRun, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2", kRun), H5Gclose);
  put_value(c, g, "c0", r.c0);
  put_value(c, g, "gamma", r.gamma);
  put_value(c, g, "kernel", r.kernel);
  put_vec3(c, g, "gravity", r.gravity);
  put_vec3(c, g, "domain_min", r.domain_min);
  put_vec3(c, g, "domain_max", r.domain_max);
  put_value(c, g, "materials", int(r.materials.size()));
  for (size_t k = 0; k < r.materials.size(); ++k) {
    const MaterialConstants& m = r.materials[k];
    const std::string name = material_group(k);
    Handle mg(c.check(H5Gcreate2(g, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2", name), H5Gclose);
    put_value(c, mg, "name", m.name);
    put_value(c, mg, "law", m.law);
    put_value(c, mg, "rho0", m.rho0);
    put_value(c, mg, "mass", m.mass);
    put_value(c, mg, "pore_ratio", m.pore_ratio);
    put_value(c, mg, "erodible", int(m.erodible));
  }
  put_value(c, g, "georef", int(r.georef));
  if (r.georef) {
    put_value(c, g, "crs", r.crs);
    put_array(c, g, "geotransform", r.geotransform.data(), 6);
  }
  put_text(c, g, "scene_text", r.scene_text);
}

RunConstants read_run(const Ctx& c, hid_t file) {
  RunConstants r;
  if (c.check(H5Lexists(file, kRun, H5P_DEFAULT), "H5Lexists", kRun) == 0) return r;  // an older snapshot
  Handle g(c.check(H5Gopen2(file, kRun, H5P_DEFAULT), "H5Gopen2", kRun), H5Gclose);
  r.present = true;
  get_value(c, g, "c0", r.c0);
  get_value(c, g, "gamma", r.gamma);
  get_value(c, g, "kernel", r.kernel);
  r.gravity = get_vec3(c, g, "gravity");
  r.domain_min = get_vec3(c, g, "domain_min");
  r.domain_max = get_vec3(c, g, "domain_max");
  int nmat = 0;
  get_value(c, g, "materials", nmat);
  if (nmat < 0 || nmat > 255) c.fail("run/materials is " + std::to_string(nmat) + ", expected 0 to 255");
  for (int k = 0; k < nmat; ++k) {
    const std::string name = material_group(size_t(k));
    if (c.check(H5Lexists(g, name.c_str(), H5P_DEFAULT), "H5Lexists", name) == 0) c.fail("missing group 'run/" + name + "'");
    Handle mg(c.check(H5Gopen2(g, name.c_str(), H5P_DEFAULT), "H5Gopen2", name), H5Gclose);
    MaterialConstants m;
    int erodible = 0;
    get_value(c, mg, "name", m.name);
    get_value(c, mg, "law", m.law);
    get_value(c, mg, "rho0", m.rho0);
    get_value(c, mg, "mass", m.mass);
    get_value(c, mg, "pore_ratio", m.pore_ratio);
    get_value(c, mg, "erodible", erodible);
    m.erodible = erodible != 0;
    r.materials.push_back(std::move(m));
  }
  int georef = 0;
  get_value(c, g, "georef", georef);
  r.georef = georef != 0;
  if (r.georef) {
    get_value(c, g, "crs", r.crs);
    get_array(c, g, "geotransform", r.geotransform.data(), 6);
  }
  r.scene_text = get_text(c, g, "scene_text");
  return r;
}

template <class T, int C, class V>
void write_field(const Ctx& c, hid_t file, const char* name, const std::vector<V>& v, const char* unit,
                 const char* desc) {
  static_assert(sizeof(V) == C * sizeof(T), "a field element must be C packed values of T");
  const int rank = C == 1 ? 1 : 2;
  const hsize_t dims[2] = {v.size(), hsize_t(C)};
  Handle space(c.check(H5Screate_simple(rank, dims, nullptr), "H5Screate_simple", name), H5Sclose);
  Handle dcpl(c.check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", name), H5Pclose);
  if (v.size() >= kChunkMin) {
    const hsize_t chunk[2] = {std::min<hsize_t>(v.size(), kChunkBytes / sizeof(V)), hsize_t(C)};
    c.check(H5Pset_chunk(dcpl, rank, chunk), "H5Pset_chunk", name);
    c.check(H5Pset_shuffle(dcpl), "H5Pset_shuffle", name);  // byte planes of floats compress far better
    c.check(H5Pset_deflate(dcpl, 1), "H5Pset_deflate", name);
  }
  Handle d(c.check(H5Dcreate2(file, name, H5Of<T>::file(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "H5Dcreate2", name),
           H5Dclose);
  if (!v.empty())  // HDF5 rejects a null buffer even for zero elements
    c.check(H5Dwrite(d, H5Of<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "H5Dwrite", name);
  put_string(c, d, "unit", unit);
  put_string(c, d, "description", desc);
}

std::string shape(const hsize_t* dims, int rank) {
  std::string s;
  for (int i = 0; i < rank; ++i) s += (i ? " x " : "") + std::to_string(dims[i]);
  return rank > 0 ? s : "scalar";
}

// The first field read (pos) fixes the particle count; `first` names it for messages.
template <class T, int C, class V>
void read_field(const Ctx& c, hid_t file, const char* name, std::vector<V>& v, hsize_t& n, const char*& first) {
  const std::string ds = std::string("dataset '") + name + "'";
  if (c.check(H5Lexists(file, name, H5P_DEFAULT), "H5Lexists", name) == 0) c.fail("missing " + ds);
  Handle d(c.check(H5Dopen2(file, name, H5P_DEFAULT), "H5Dopen2", name), H5Dclose);
  Handle space(c.check(H5Dget_space(d), "H5Dget_space", name), H5Sclose);
  hsize_t dims[H5S_MAX_RANK] = {};
  const int rank = c.check(H5Sget_simple_extent_dims(space, dims, nullptr), "H5Sget_simple_extent_dims", name);
  if (rank != (C == 1 ? 1 : 2) || (C > 1 && dims[1] != hsize_t(C)))
    c.fail(ds + " has shape " + shape(dims, rank) + ", expected " + (C == 1 ? "N" : "N x " + std::to_string(C)));
  if (!first) {
    first = name;
    n = dims[0];
  } else if (dims[0] != n) {
    c.fail("inconsistent lengths: " + ds + " has " + std::to_string(dims[0]) + " rows, '" + first + "' has " +
           std::to_string(n));
  }
  v.resize(n);
  if (n) c.check(H5Dread(d, H5Of<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "H5Dread", name);
}

}  // namespace

void write_snapshot(const std::string& path, const ParticleSet& p, const SnapshotMeta& meta) {
  const Ctx c{path, false};
#define SK_CHECK_SIZE(m, T, C, unit, desc)                                                              \
  if (p.m.size() != p.size())                                                                           \
    c.fail("field '" #m "' has " + std::to_string(p.m.size()) + " entries, pos has " + std::to_string(p.size()));
  SEKIRYU_PARTICLE_FIELDS(SK_CHECK_SIZE)
#undef SK_CHECK_SIZE
  if (!p.stress.empty() && p.stress.size() != p.size())
    c.fail("field 'stress' has " + std::to_string(p.stress.size()) + " entries, pos has " + std::to_string(p.size()));
  if (!p.pore_pressure.empty() && p.pore_pressure.size() != p.size())
    c.fail("field 'pore_pressure' has " + std::to_string(p.pore_pressure.size()) + " entries, pos has " + std::to_string(p.size()));

  const std::string tmp = path + ".tmp";
  QuietHdf5 quiet;
  try {
    Handle f(c.check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "H5Fcreate", tmp), H5Fclose);
    put_string(c, f, "format", kFormat);
#define SK_PUT_META(m) put_value(c, f, #m, meta.m);
    SK_META_FIELDS(SK_PUT_META)
#undef SK_PUT_META
    if (meta.run.present) write_run(c, f, meta.run);
    if (!meta.inflow.empty()) put_array(c, f, kInflow, meta.inflow.data(), meta.inflow.size());
#define SK_PUT_FIELD(m, T, C, unit, desc) write_field<T, C>(c, f, #m, p.m, unit, desc);
    SEKIRYU_PARTICLE_FIELDS(SK_PUT_FIELD)
#undef SK_PUT_FIELD
    if (!p.stress.empty())
      write_field<float, 6>(c, f, kStress, p.stress, "Pa",
                            "elastoplastic deviatoric stress xx xy xz yy yz zz (only with an elastoplastic material)");
    if (!p.pore_pressure.empty())
      write_field<float, 1>(c, f, kPore, p.pore_pressure, "Pa",
                            "pore-water pressure p_w (only with a material's pore_pressure; 0 on boundaries)");
    c.check(f.close(), "H5Fclose", tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);  // replaces an existing snapshot atomically
    if (ec) c.fail("rename from '" + tmp + "' failed: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

ParticleSet read_snapshot(const std::string& path, SnapshotMeta* meta) {
  const Ctx c{path, true};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) c.fail("file not found");
  QuietHdf5 quiet;
#if H5_VERSION_GE(1, 12, 0)
  const htri_t is_hdf5 = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
#endif
  if (c.check(is_hdf5, "H5Fis_hdf5") == 0) c.fail("not an HDF5 file");
  Handle f(c.check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "H5Fopen"), H5Fclose);
  if (const std::string fmt = get_string(c, f, "format"); fmt != kFormat)
    c.fail("format attribute is '" + fmt + "', expected '" + kFormat + "'");

  ParticleSet p;
  hsize_t n = 0;
  const char* first = nullptr;
#define SK_GET_FIELD(m, T, C, unit, desc) read_field<T, C>(c, f, #m, p.m, n, first);
  SEKIRYU_PARTICLE_FIELDS(SK_GET_FIELD)
#undef SK_GET_FIELD
  if (c.check(H5Lexists(f, kStress, H5P_DEFAULT), "H5Lexists", kStress) > 0)
    read_field<float, 6>(c, f, kStress, p.stress, n, first);
  if (c.check(H5Lexists(f, kPore, H5P_DEFAULT), "H5Lexists", kPore) > 0)
    read_field<float, 1>(c, f, kPore, p.pore_pressure, n, first);
  if (meta) {
    SnapshotMeta m;
#define SK_GET_META(x) get_value(c, f, #x, m.x);
    SK_META_FIELDS(SK_GET_META)
#undef SK_GET_META
    m.run = read_run(c, f);
    if (c.check(H5Aexists(f, kInflow), "H5Aexists", kInflow) > 0) {
      Handle a(c.check(H5Aopen(f, kInflow, H5P_DEFAULT), "H5Aopen", kInflow), H5Aclose);
      Handle space(c.check(H5Aget_space(a), "H5Aget_space", kInflow), H5Sclose);
      const hssize_t nv = H5Sget_simple_extent_npoints(space);
      if (nv < 1 || nv > 255) c.fail(std::string("attribute '") + kInflow + "' holds " + std::to_string(nv) + " values, expected 1 to 255");
      m.inflow.resize(size_t(nv));
      get_array(c, f, kInflow, m.inflow.data(), hsize_t(nv));
    }
    *meta = std::move(m);
  }
  return p;
}

}  // namespace sekiryu
