#include "sekiryu/post/vtk_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace sekiryu;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const size_t from = at + key.size();
  return tag.substr(from, tag.find('"', from) - from);
}

// Every "<tag ...>" element start in text, in order.
std::vector<std::string> tags(const std::string& text, const std::string& tag) {
  std::vector<std::string> r;
  for (size_t at = text.find("<" + tag + " "); at != std::string::npos; at = text.find("<" + tag + " ", at + 1))
    r.push_back(text.substr(at, text.find('>', at) - at + 1));
  return r;
}

ParticleSet sample(size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.pos[i] = {5000.0 + u(rng), -3000.0 + u(rng), 800.0 + u(rng)};
    p.vel[i] = {float(u(rng)), float(u(rng)), float(u(rng))};
    p.rho[i] = float(1000 + u(rng));
    p.id[i] = uint32_t(100 + i);
    p.kind[i] = uint8_t(i % 3);
    p.group[i] = uint8_t(i % 2);
  }
  return p;
}

struct Array {
  std::string type, comps;
  uint64_t offset;
};

// A .vtu split into its XML header, its arrays (by name) and the raw appended bytes.
struct Vtu {
  std::string header, raw;
  std::map<std::string, Array> arrays;

  template <class T> std::vector<T> block(const std::string& name) const {
    const Array& a = arrays.at(name);
    uint64_t bytes = 0;
    std::memcpy(&bytes, raw.data() + a.offset, sizeof bytes);
    EXPECT_EQ(bytes % sizeof(T), 0u) << name;
    std::vector<T> v(bytes / sizeof(T));
    if (bytes) std::memcpy(v.data(), raw.data() + a.offset + sizeof bytes, bytes);
    return v;
  }
};

Vtu parse(const std::string& text) {
  Vtu v;
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos);
  const size_t underscore = text.find('_', at + marker.size());
  v.header = text.substr(0, at);
  v.raw = text.substr(underscore + 1);
  for (const std::string& t : tags(v.header, "DataArray")) {
    EXPECT_EQ(attr(t, "format"), "appended") << t;
    EXPECT_FALSE(attr(t, "offset").empty()) << t;
    v.arrays[attr(t, "Name")] = {attr(t, "type"), attr(t, "NumberOfComponents"), std::stoull(attr(t, "offset"))};
  }
  return v;
}

class VtkWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sekiryu_vtk_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(VtkWriter, VtuHeaderAndAppendedBlocksDecode) {
  const size_t n = 13;
  const ParticleSet p = sample(n);
  SnapshotMeta meta;
  meta.time = 0.123456789012345;
  const fs::path path = dir_ / "out_0001.vtu";
  post::write_vtu(path.string(), p, meta);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));

  const std::string text = slurp(path);
  const Vtu v = parse(text);
  EXPECT_NE(v.header.find("byte_order=\"LittleEndian\""), std::string::npos);
  EXPECT_NE(v.header.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(v.header.find("NumberOfPoints=\"13\""), std::string::npos);
  EXPECT_NE(v.header.find("NumberOfCells=\"13\""), std::string::npos);

  // Every particle field except pos is point data; pos is the points.
  const std::map<std::string, std::pair<std::string, std::string>> expected = {
      {"TimeValue", {"Float64", ""}}, {"pos", {"Float64", "3"}},       {"vel", {"Float32", "3"}},
      {"rho", {"Float32", ""}},       {"id", {"UInt32", ""}},          {"kind", {"UInt8", ""}},
      {"group", {"UInt8", ""}},       {"material", {"UInt8", ""}},     {"connectivity", {"Int64", ""}}, {"offsets", {"Int64", ""}},
      {"types", {"UInt8", ""}}};
  ASSERT_EQ(v.arrays.size(), expected.size());
  for (const auto& [name, tc] : expected) {
    ASSERT_TRUE(v.arrays.count(name)) << name;
    EXPECT_EQ(v.arrays.at(name).type, tc.first) << name;
    EXPECT_EQ(v.arrays.at(name).comps, tc.second) << name;
  }

  // The blocks tile the appended section exactly, up to the closing tags.
  std::vector<uint64_t> offsets;
  for (const auto& [name, a] : v.arrays) offsets.push_back(a.offset);
  std::sort(offsets.begin(), offsets.end());
  uint64_t end = 0;
  for (uint64_t o : offsets) {
    EXPECT_EQ(o, end);
    uint64_t bytes = 0;
    std::memcpy(&bytes, v.raw.data() + o, sizeof bytes);
    end = o + sizeof bytes + bytes;
  }
  EXPECT_EQ(v.raw.substr(end), "\n  </AppendedData>\n</VTKFile>\n");

  const auto pos = v.block<Vec3d>("pos");
  ASSERT_EQ(pos.size(), n);
  EXPECT_EQ(std::memcmp(pos.data(), p.pos.data(), n * sizeof(Vec3d)), 0);
  const auto vel = v.block<Vec3f>("vel");
  ASSERT_EQ(vel.size(), n);
  EXPECT_EQ(std::memcmp(vel.data(), p.vel.data(), n * sizeof(Vec3f)), 0);
  EXPECT_EQ(v.block<uint32_t>("id"), p.id);
  EXPECT_EQ(v.block<uint8_t>("kind"), p.kind);
  EXPECT_EQ(v.block<double>("TimeValue"), std::vector<double>{meta.time});
  const auto conn = v.block<int64_t>("connectivity"), offs = v.block<int64_t>("offsets");
  ASSERT_EQ(conn.size(), n);
  ASSERT_EQ(offs.size(), n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(conn[i], int64_t(i));
    EXPECT_EQ(offs[i], int64_t(i + 1));
  }
  EXPECT_EQ(v.block<uint8_t>("types"), std::vector<uint8_t>(n, 1));
}

TEST_F(VtkWriter, EmptySetIsValid) {
  const fs::path path = dir_ / "empty.vtu";
  post::write_vtu(path.string(), ParticleSet{}, SnapshotMeta{});
  const Vtu v = parse(slurp(path));
  EXPECT_NE(v.header.find("NumberOfPoints=\"0\""), std::string::npos);
  EXPECT_TRUE(v.block<Vec3d>("pos").empty());
}

TEST_F(VtkWriter, RejectsInconsistentFields) {
  ParticleSet p = sample(4);
  p.id.pop_back();
  const fs::path path = dir_ / "bad.vtu";
  EXPECT_THROW(post::write_vtu(path.string(), p, SnapshotMeta{}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST_F(VtkWriter, PvdListsEntriesInOrder) {
  const fs::path pvd = dir_ / "series.pvd";
  post::PvdSeries series(pvd.string());
  const std::vector<std::pair<double, std::string>> in = {
      {0.0, "out_0000.vtu"}, {0.05, "out_0001.vtu"}, {1.00000001, "a&b_0002.vtu"}};
  const std::vector<std::string> escaped = {"out_0000.vtu", "out_0001.vtu", "a&amp;b_0002.vtu"};
  for (size_t k = 0; k < in.size(); ++k) {
    series.add(in[k].first, in[k].second);
    EXPECT_FALSE(fs::exists(pvd.string() + ".tmp"));

    const std::vector<std::string> sets = tags(slurp(pvd), "DataSet");
    ASSERT_EQ(sets.size(), k + 1);  // each add rewrites the whole index
    for (size_t i = 0; i <= k; ++i) {
      char ts[32];
      std::snprintf(ts, sizeof ts, "%.9g", in[i].first);
      EXPECT_EQ(attr(sets[i], "timestep"), ts);
      EXPECT_EQ(attr(sets[i], "part"), "0");
      EXPECT_EQ(attr(sets[i], "file"), escaped[i]);
    }
  }
  EXPECT_NE(slurp(pvd).find("timestep=\"1.00000001\""), std::string::npos);
}

// A restart continues the series: the index keeps the entries up to the checkpoint's time
// (it used to list the continued run's snapshots only) and the new ones follow; entries past
// the checkpoint, from the run being continued, go.
TEST_F(VtkWriter, PvdContinuedKeepsEntriesUpToTheCheckpoint) {
  const fs::path pvd = dir_ / "continued.pvd";
  {
    post::PvdSeries first(pvd.string());
    for (int k = 0; k < 5; ++k) first.add(0.1 * k, "p_000" + std::to_string(k) + ".vtu");
    first.add(0.5, "a&b.vtu");
  }
  post::PvdSeries continued(pvd.string(), 0.2);  // restart from p_0002 (t = 0.2)
  EXPECT_EQ(tags(slurp(pvd), "DataSet").size(), 6u) << "nothing is rewritten before the first add";
  continued.add(0.3, "p_0003.vtu");
  std::vector<std::string> sets = tags(slurp(pvd), "DataSet");
  ASSERT_EQ(sets.size(), 4u);
  const char* files[] = {"p_0000.vtu", "p_0001.vtu", "p_0002.vtu", "p_0003.vtu"};
  const char* times[] = {"0", "0.1", "0.2", "0.3"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(attr(sets[i], "file"), files[i]);
    EXPECT_EQ(attr(sets[i], "timestep"), times[i]);
  }
  // Escaped names come back as written; a missing index starts empty.
  post::PvdSeries again(pvd.string(), 1.0);
  again.add(0.6, "a&b.vtu");
  post::PvdSeries twice(pvd.string(), 1.0);
  twice.add(0.7, "z.vtu");
  sets = tags(slurp(pvd), "DataSet");
  ASSERT_EQ(sets.size(), 6u);
  EXPECT_EQ(attr(sets[4], "file"), "a&amp;b.vtu");
  EXPECT_EQ(attr(sets[5], "file"), "z.vtu");
  post::PvdSeries fresh((dir_ / "none.pvd").string(), 1.0);
  fresh.add(0, "x.vtu");
  EXPECT_EQ(tags(slurp(dir_ / "none.pvd"), "DataSet").size(), 1u);
}

}  // namespace
