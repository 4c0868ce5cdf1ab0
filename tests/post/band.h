#pragma once
// One raster band read whole (values, geotransform, metadata) for the product tests.
#include <gtest/gtest.h>

#include <gdal_priv.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sekiryu::post {

struct Band {
  std::vector<float> v;
  std::array<double, 6> gt{};
  int nx = 0, ny = 0;
  std::map<std::string, std::string> tags;  // the default-domain metadata
  float at(double x, double y) const {
    const int c = int(std::floor((x - gt[0]) / gt[1])), r = int(std::floor((y - gt[3]) / gt[5]));
    return v[size_t(r) * size_t(nx) + size_t(c)];
  }
  // The centre of cell (c, row) and its area.
  double x(int c) const { return gt[0] + (c + 0.5) * gt[1]; }
  double y(int row) const { return gt[3] + (row + 0.5) * gt[5]; }
  double cell_area() const { return std::abs(gt[1] * gt[5]); }
  float max() const { return *std::max_element(v.begin(), v.end()); }
  std::string tag(const std::string& k) const {
    const auto it = tags.find(k);
    return it == tags.end() ? std::string() : it->second;
  }
};

inline Band read_band(const std::filesystem::path& file) {
  GDALAllRegister();
  Band b;
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_RASTER, nullptr, nullptr, nullptr)));
  EXPECT_TRUE(ds) << file;
  if (!ds) return b;
  ds->GetGeoTransform(b.gt.data());
  b.nx = ds->GetRasterXSize();
  b.ny = ds->GetRasterYSize();
  b.v.resize(size_t(b.nx) * size_t(b.ny));
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, b.nx, b.ny, b.v.data(), b.nx, b.ny, GDT_Float32, 0, 0), CE_None);
  if (char** md = ds->GetMetadata())
    for (; *md; ++md) {
      const std::string kv = *md;
      const size_t eq = kv.find('=');
      if (eq != std::string::npos) b.tags[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
  return b;
}

// Value of a raster file's first band at a map point (NaN if it cannot be read there).
inline float value_at(const std::filesystem::path& file, double x, double y) {
  std::unique_ptr<GDALDataset> ds(GDALDataset::FromHandle(GDALOpenEx(file.c_str(), GDAL_OF_RASTER, nullptr, nullptr, nullptr)));
  if (!ds) return NAN;
  std::array<double, 6> gt{};
  ds->GetGeoTransform(gt.data());
  const int c = int(std::floor((x - gt[0]) / gt[1])), r = int(std::floor((y - gt[3]) / gt[5]));
  float v = NAN;
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, c, r, 1, 1, &v, 1, 1, GDT_Float32, 0, 0) != CE_None) return NAN;
  return v;
}

}  // namespace sekiryu::post
