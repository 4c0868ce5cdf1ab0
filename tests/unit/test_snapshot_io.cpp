#include "sekiryu/sim/snapshot_io.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "sekiryu/sim/scene.h"

namespace fs = std::filesystem;
using namespace sekiryu;

namespace {

ParticleSet random_particles(size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    // Kilometre-scale coordinates with full 53-bit mantissas: a float round trip would lose them.
    p.pos[i] = {5000.0 + u(rng), 5000.0 + u(rng), 1200.0 + u(rng)};
    p.vel[i] = {float(10 * u(rng)), float(10 * u(rng)), float(10 * u(rng))};
    p.rho[i] = float(1000 + 50 * u(rng));
    p.kind[i] = uint8_t(rng() % 3);
    p.group[i] = uint8_t(rng() % 4);
  }
  std::iota(p.id.begin(), p.id.end(), 0u);
  std::shuffle(p.id.begin(), p.id.end(), rng);
  return p;
}

SnapshotMeta sample_meta() {
  SnapshotMeta m;
  m.time = 1.2345678901234567;
  m.step = 1234567890123L;  // needs 64 bits
  m.dt = 3.0e-5;
  m.dp = 0.01;
  m.h = 0.017320508075688773;
  m.rho0 = 1000.0;
  m.mass = 1.0e-3;
  m.dimension = 2;
  m.scene = "dam_break";
  m.scene_file = "/data/scènes/dam break.yaml";
  return m;
}

template <class V> bool same_bytes(const std::vector<V>& a, const std::vector<V>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(V)) == 0);
}

void expect_same(const ParticleSet& a, const ParticleSet& b) {
#define SK_SAME(m, T, C, unit, desc) EXPECT_TRUE(same_bytes(a.m, b.m)) << "field " #m;
  SEKIRYU_PARTICLE_FIELDS(SK_SAME)
#undef SK_SAME
}

// Runs fn, expects an InputError whose message contains every one of `parts`.
void expect_input_error(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& s : parts) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

class SnapshotIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sekiryu_snapshot_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(SnapshotIo, RoundTripKeepsEveryFieldAndMetaExactly) {
  for (size_t n : {size_t(0), size_t(17), size_t(5000)}) {  // empty, contiguous, chunked
    SCOPED_TRACE(n);
    const ParticleSet p = random_particles(n, unsigned(n));
    if (n) {
      ASSERT_NE(double(float(p.pos[0].x)), p.pos[0].x);
    }
    SnapshotMeta m = sample_meta();
    if (n == 0) m.scene_file = "";
    const std::string path = file("snap_" + std::to_string(n) + ".h5");
    write_snapshot(path, p, m);
    EXPECT_FALSE(fs::exists(path + ".tmp"));

    SnapshotMeta r;
    expect_same(p, read_snapshot(path, &r));
    EXPECT_EQ(r.time, m.time);
    EXPECT_EQ(r.step, m.step);
    EXPECT_EQ(r.dt, m.dt);
    EXPECT_EQ(r.dp, m.dp);
    EXPECT_EQ(r.h, m.h);
    EXPECT_EQ(r.rho0, m.rho0);
    EXPECT_EQ(r.mass, m.mass);
    EXPECT_EQ(r.dimension, m.dimension);
    EXPECT_EQ(r.scene, m.scene);
    EXPECT_EQ(r.scene_file, m.scene_file);
    expect_same(p, read_snapshot(path));  // meta is optional
  }
}

// Reads pos, its unit and the layout back with the bare C API, independently of read_snapshot.
TEST_F(SnapshotIo, FileLayoutSeenThroughTheCApi) {
  for (size_t n : {size_t(100), size_t(5000)}) {
    SCOPED_TRACE(n);
    const ParticleSet p = random_particles(n, 7);
    const std::string path = file("layout.h5");
    write_snapshot(path, p, sample_meta());

    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "pos", H5P_DEFAULT);
    ASSERT_GE(d, 0);
    const hid_t space = H5Dget_space(d);
    hsize_t dims[2] = {};
    ASSERT_EQ(H5Sget_simple_extent_dims(space, dims, nullptr), 2);
    EXPECT_EQ(dims[0], n);
    EXPECT_EQ(dims[1], 3u);
    std::vector<Vec3d> pos(n);
    ASSERT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pos.data()), 0);
    EXPECT_TRUE(same_bytes(pos, p.pos));

    const hid_t ftype = H5Dget_type(d);
    EXPECT_GT(H5Tequal(ftype, H5T_IEEE_F64LE), 0);
    const hid_t dcpl = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(dcpl), n >= 4096 ? H5D_CHUNKED : H5D_CONTIGUOUS);
    EXPECT_EQ(H5Pget_nfilters(dcpl), n >= 4096 ? 2 : 0);

    for (auto [obj, name, want] : {std::tuple{d, "unit", "m"}, std::tuple{f, "format", "sekiryu-snapshot-1"}}) {
      const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
      ASSERT_GE(a, 0) << name;
      const hid_t t = H5Aget_type(a);
      std::string s(H5Tget_size(t), '\0');
      ASSERT_GE(H5Aread(a, t, s.data()), 0);
      EXPECT_STREQ(s.c_str(), want);
      H5Tclose(t);
      H5Aclose(a);
    }
    H5Pclose(dcpl);
    H5Tclose(ftype);
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
  }
}

TEST_F(SnapshotIo, OverwritesAnExistingSnapshot) {
  const std::string path = file("snap.h5");
  write_snapshot(path, random_particles(10, 1), sample_meta());
  const ParticleSet second = random_particles(20, 2);
  write_snapshot(path, second, sample_meta());
  expect_same(second, read_snapshot(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(SnapshotIo, MissingFile) {
  const std::string path = file("nope.h5");
  expect_input_error([&] { read_snapshot(path); }, {path, "not found"});
}

TEST_F(SnapshotIo, TruncatedFile) {
  const std::string path = file("cut.h5");
  write_snapshot(path, random_particles(5000, 3), sample_meta());
  fs::resize_file(path, fs::file_size(path) / 2);
  expect_input_error([&] { read_snapshot(path); }, {path});
}

TEST_F(SnapshotIo, NotAnHdf5File) {
  const std::string text = file("scene.yaml"), empty = file("empty.h5");
  std::ofstream(text) << "name: dam_break\ndp: 0.01\n";
  std::ofstream{empty};
  expect_input_error([&] { read_snapshot(text); }, {text, "not an HDF5 file"});
  expect_input_error([&] { read_snapshot(empty); }, {empty, "not an HDF5 file"});
}

// Writes a valid snapshot, then damages it with the C API.
class DamagedSnapshot : public SnapshotIo {
 protected:
  void damage(const std::function<void(hid_t)>& edit) {
    path_ = file("damaged.h5");
    write_snapshot(path_, random_particles(50, 4), sample_meta());
    const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    edit(f);
    ASSERT_GE(H5Fclose(f), 0);
  }
  std::string path_;
};

TEST_F(DamagedSnapshot, WrongFormatAttribute) {
  damage([](hid_t f) {
    ASSERT_GE(H5Adelete(f, "format"), 0);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 8);
    const hid_t s = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "format", t, s, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Awrite(a, t, "other-1"), 0);
    H5Aclose(a);
    H5Sclose(s);
    H5Tclose(t);
  });
  expect_input_error([&] { read_snapshot(path_); }, {path_, "format", "other-1"});
}

TEST_F(DamagedSnapshot, MissingDataset) {
  damage([](hid_t f) { ASSERT_GE(H5Ldelete(f, "rho", H5P_DEFAULT), 0); });
  expect_input_error([&] { read_snapshot(path_); }, {path_, "missing dataset 'rho'"});
}

TEST_F(DamagedSnapshot, InconsistentLengths) {
  damage([](hid_t f) {
    ASSERT_GE(H5Ldelete(f, "vel", H5P_DEFAULT), 0);
    const hsize_t dims[2] = {49, 3};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "vel", H5T_IEEE_F32LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Sclose(s);
  });
  expect_input_error([&] { read_snapshot(path_); }, {path_, "inconsistent lengths", "'vel' has 49", "'pos' has 50"});
}

TEST_F(SnapshotIo, WriteFailuresNameThePathAndLeaveNoTmp) {
  const std::string no_dir = file("missing_dir/snap.h5");
  try {
    write_snapshot(no_dir, random_particles(5, 5), sample_meta());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(no_dir), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("H5Fcreate"), std::string::npos) << e.what();
  }

  // The HDF5 part succeeds and the rename onto a directory fails: the tmp file must go.
  const std::string dir_target = file("a_directory");
  fs::create_directories(fs::path(dir_target) / "child");
  EXPECT_THROW(write_snapshot(dir_target, random_particles(5, 5), sample_meta()), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_target + ".tmp"));

  ParticleSet bad = random_particles(5, 5);
  bad.rho.pop_back();
  const std::string bad_path = file("bad.h5");
  EXPECT_THROW(write_snapshot(bad_path, bad, sample_meta()), std::runtime_error);
  EXPECT_FALSE(fs::exists(bad_path));
  EXPECT_FALSE(fs::exists(bad_path + ".tmp"));
}

}  // namespace
