// Dtm: band 1 of a GDAL raster with its georeference; bilinear sampling between pixel centres.
#include "sekiryu/terrain/dtm.h"

#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "gdal_util.h"
#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

using detail::num;

// Pixel coordinates (fractional, pixel-is-area) of a projected point.
bool to_pixel(const std::array<double, 6>& gt, double x, double y, double& u, double& v) {
  const double det = gt[1] * gt[5] - gt[2] * gt[4];
  if (det == 0) return false;
  const double dx = x - gt[0], dy = y - gt[3];
  u = (gt[5] * dx - gt[2] * dy) / det;
  v = (-gt[4] * dx + gt[1] * dy) / det;
  return true;
}

void corner(const std::array<double, 6>& gt, double u, double v, double& x, double& y) {
  x = gt[0] + u * gt[1] + v * gt[2];
  y = gt[3] + u * gt[4] + v * gt[5];
}

Bounds2 pixel_box(const std::array<double, 6>& gt, double u0, double v0, double u1, double v1) {
  Bounds2 b{1e300, 1e300, -1e300, -1e300};
  for (double u : {u0, u1})
    for (double v : {v0, v1}) {
      double x, y;
      corner(gt, u, v, x, y);
      b.xmin = std::min(b.xmin, x); b.xmax = std::max(b.xmax, x);
      b.ymin = std::min(b.ymin, y); b.ymax = std::max(b.ymax, y);
    }
  return b;
}

}  // namespace

std::optional<double> Dtm::elevation(double x, double y) const {
  double u, v;
  if (nx < 2 || ny < 2 || !to_pixel(geotransform, x, y, u, v)) return std::nullopt;
  if (!(u >= 0 && u <= nx && v >= 0 && v <= ny)) return std::nullopt;
  const double fu = u - 0.5, fv = v - 0.5;  // centre coordinates
  const int i0 = std::clamp(int(std::floor(fu)), 0, nx - 2);
  const int j0 = std::clamp(int(std::floor(fv)), 0, ny - 2);
  const double a = fu - i0, b = fv - j0;  // in [-0.5, 1.5] at the outer half pixel
  const double z00 = value(i0, j0), z10 = value(i0 + 1, j0), z01 = value(i0, j0 + 1), z11 = value(i0 + 1, j0 + 1);
  // Where the point lies within the outer half pixel, only the nearest pixels matter.
  const double w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
  double zsum = 0;
  for (auto [w, zz] : {std::pair{w00, z00}, {w10, z10}, {w01, z01}, {w11, z11}}) {
    if (std::isnan(zz)) return std::nullopt;
    zsum += w * zz;
  }
  return zsum;
}

Bounds2 Dtm::footprint() const { return pixel_box(geotransform, 0, 0, nx, ny); }

Bounds2 Dtm::valid_bounds() const {
  int i0 = nx, i1 = -1, j0 = ny, j1 = -1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (!std::isnan(value(i, j))) {
        i0 = std::min(i0, i); i1 = std::max(i1, i);
        j0 = std::min(j0, j); j1 = std::max(j1, j);
      }
  if (i1 < 0) return Bounds2{0, 0, -1, -1};
  return pixel_box(geotransform, i0, j0, i1 + 1, j1 + 1);
}

double Dtm::cell_area() const {
  return std::abs(geotransform[1] * geotransform[5] - geotransform[2] * geotransform[4]);
}

size_t Dtm::valid_count() const {
  size_t c = 0;
  for (float v : z) c += !std::isnan(v);
  return c;
}

std::string crs_to_wkt(const std::string& definition, const std::string& what) {
  detail::register_gdal();
  detail::QuietGdal quiet;
  OGRSpatialReference srs;
  if (srs.SetFromUserInput(definition.c_str()) != OGRERR_NONE)
    throw InputError(what + ": '" + definition + "' is not a CRS GDAL knows (" + detail::QuietGdal::last_error() +
                     "); give e.g. EPSG:32633");
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

bool same_crs(const std::string& a, const std::string& b) {
  detail::register_gdal();
  detail::QuietGdal quiet;
  OGRSpatialReference sa, sb;
  if (sa.SetFromUserInput(a.c_str()) != OGRERR_NONE || sb.SetFromUserInput(b.c_str()) != OGRERR_NONE) return false;
  return sa.IsSame(&sb);
}

Dtm load_dtm(const std::string& path, const std::string& crs, double reproject_resolution) {
  detail::register_gdal();
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such raster file (--dtm)");
  detail::QuietGdal quiet;
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_VERBOSE_ERROR));
  if (!ds) throw InputError(path + ": not a raster GDAL can read (" + detail::QuietGdal::last_error() + ")");
  if (ds->GetRasterCount() < 1) throw InputError(path + ": the raster has no band");
  Dtm d;
  d.file = path;
  d.nx = ds->GetRasterXSize();
  d.ny = ds->GetRasterYSize();
  if (d.nx < 2 || d.ny < 2)
    throw InputError(path + ": the raster is " + std::to_string(d.nx) + " x " + std::to_string(d.ny) +
                     " pixels; bilinear sampling needs at least 2 x 2");
  if (ds->GetGeoTransform(d.geotransform.data()) != CE_None)
    throw InputError(path + ": the raster has no geotransform (georeference it, e.g. gdal_translate -a_ullr ... -a_srs EPSG:n)");
  const char* aop = ds->GetMetadataItem("AREA_OR_POINT");
  d.pixel_is_point = aop && std::string(aop) == "Point";

  OGRSpatialReference srs;
  if (!crs.empty()) {
    if (srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE)
      throw InputError(path + ": --crs '" + crs + "' is not a CRS GDAL knows (" + detail::QuietGdal::last_error() + ")");
  } else if (const OGRSpatialReference* own = ds->GetSpatialRef(); own && !own->IsEmpty()) {
    srs = *own;
  } else {
    throw InputError(path + ": the raster has no CRS; give its projected CRS with --crs EPSG:<code> (e.g. --crs EPSG:32633 for UTM 33N)");
  }
  if (srs.IsGeographic()) {
    // The UTM zone of the footprint's centre (in the raster's own axis order: GDAL rasters
    // keep longitude, latitude as x, y).
    const Bounds2 fp = d.footprint();
    const double lon = 0.5 * (fp.xmin + fp.xmax), lat = 0.5 * (fp.ymin + fp.ymax);
    std::string utm;
    if (lon >= -180 && lon <= 180 && lat >= -80 && lat <= 84) {
      const int zone = std::clamp(int(std::floor((lon + 180) / 6)) + 1, 1, 60);
      utm = "EPSG:" + std::to_string((lat >= 0 ? 32600 : 32700) + zone);
    }
    if (!(reproject_resolution > 0) || utm.empty())
      throw InputError(path + ": the raster's CRS is geographic (degrees); sekiryu needs metres. " +
                       (utm.empty() ? std::string("Its centre (") + num(lon) + ", " + num(lat) +
                                          ") has no UTM zone; reproject it to a projected CRS with gdalwarp -t_srs EPSG:<code>"
                                    : "Pass --reproject-resolution <cell m> to reproject it to " + utm +
                                          ", or reproject it first, e.g. gdalwarp -t_srs " + utm +
                                          " -tr <cell m> <cell m> -r bilinear " + path + " dtm_utm.tif"));
    // gdalwarp as a library call: bilinear, exact transformation (-et 0), cells aligned to
    // multiples of the resolution (-tap), float elevations with NaN outside the source.
    const std::string tr = num(reproject_resolution);
    std::vector<std::string> args = {"-t_srs", utm, "-tr", tr, tr, "-tap", "-r", "bilinear", "-et", "0",
                                     "-ot", "Float32", "-dstnodata", "nan", "-of", "MEM"};
    if (!crs.empty()) args.insert(args.end(), {"-s_srs", crs});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(argv.data(), nullptr);
    if (!wo) throw InputError(path + ": cannot set up the reprojection (" + detail::QuietGdal::last_error() + ")");
    GDALDatasetH src = GDALDataset::ToHandle(ds.get());
    int usage_error = 0;
    GDALDatasetH warped = GDALWarp("", nullptr, 1, &src, wo, &usage_error);
    GDALWarpAppOptionsFree(wo);
    if (!warped)
      throw InputError(path + ": reprojecting to " + utm + " at " + tr + " m failed (" + detail::QuietGdal::last_error() + ")");
    ds.reset(GDALDataset::FromHandle(warped));
    d.nx = ds->GetRasterXSize();
    d.ny = ds->GetRasterYSize();
    ds->GetGeoTransform(d.geotransform.data());
    srs.SetFromUserInput(utm.c_str());
    d.reprojected_from = path;
    d.file = path + " (reprojected to " + utm + " at " + tr + " m)";
  }
  if (!srs.IsProjected())
    throw InputError(path + ": the raster's CRS is not a projected CRS; reproject it with gdalwarp -t_srs EPSG:<UTM zone>");
  if (const double unit = srs.GetLinearUnits(); std::abs(unit - 1.0) > 1e-9)
    throw InputError(path + ": the CRS's linear unit is " + num(unit) + " m, not the metre; reproject to a metric CRS with gdalwarp -t_srs EPSG:<code>");
  {
    char* wkt = nullptr;
    srs.exportToWkt(&wkt);
    d.crs_wkt = wkt ? wkt : "";
    CPLFree(wkt);
    OGRSpatialReference id = srs;
    if (id.AutoIdentifyEPSG() == OGRERR_NONE || id.GetAuthorityCode(nullptr)) {
      const char* auth = id.GetAuthorityName(nullptr);
      const char* code = id.GetAuthorityCode(nullptr);
      if (auth && code) d.crs_name = std::string(auth) + ":" + code;
    }
  }

  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nd = band->GetNoDataValue(&has_nodata);
  if (has_nodata) d.nodata = nd;
  d.z.resize(size_t(d.nx) * size_t(d.ny));
  if (band->RasterIO(GF_Read, 0, 0, d.nx, d.ny, d.z.data(), d.nx, d.ny, GDT_Float32, 0, 0) != CE_None)
    throw InputError(path + ": reading band 1 failed (" + detail::QuietGdal::last_error() + ")");
  const float ndf = float(nd);
  for (float& v : d.z)
    if ((has_nodata && (v == ndf || (std::isnan(nd) && std::isnan(v)))) || !std::isfinite(v))
      v = std::numeric_limits<float>::quiet_NaN();
  if (d.valid_count() == 0) throw InputError(path + ": every pixel of band 1 is nodata");
  // An undeclared nodata value (1e30, -3.4e38) read as an elevation made lattice counts wrap;
  // no terrain or depth lies 100 km from its datum.
  for (size_t k = 0; k < d.z.size(); ++k)
    if (std::abs(d.z[k]) > kMaxElevation) {
      char b[160];
      std::snprintf(b, sizeof b, ": band 1 row %zu column %zu holds an elevation of %.6g m, outside -%g .. %g m", k / size_t(d.nx),
                    k % size_t(d.nx), double(d.z[k]), kMaxElevation, kMaxElevation);
      throw InputError(path + b + "; if it marks missing data, declare it as nodata (gdal_edit.py -a_nodata VALUE)");
    }
  return d;
}

}  // namespace sekiryu::terrain
