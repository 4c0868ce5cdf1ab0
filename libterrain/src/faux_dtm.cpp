// FauxDtm: analytic surfaces written as GeoTIFFs (tests and examples).
#include "sekiryu/terrain/faux_dtm.h"

#include <ogr_spatialref.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "gdal_util.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::terrain {

double faux_elevation(const FauxDtmSpec& s, double x, double y) {
  const double xc = s.x0 + 0.5 * s.nx * s.cell, yc = s.y0 - 0.5 * s.ny * s.cell;
  switch (s.shape) {
    case FauxShape::plane: return s.z0;
    case FauxShape::tilted_plane: return s.z0 - s.slope * (x - s.x0);
    case FauxShape::v_channel: return s.z0 - s.slope * (x - s.x0) + s.side * std::abs(y - yc);
    case FauxShape::cone: return s.z0 - s.slope * std::hypot(x - xc, y - yc);
  }
  return s.z0;
}

std::string write_faux_dtm(const FauxDtmSpec& s, const std::string& path) {
  detail::register_gdal();
  detail::QuietGdal quiet;
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw InputError("GDAL has no GTiff driver");
  GDALDatasetUniquePtr ds(drv->Create(path.c_str(), s.nx, s.ny, 1, GDT_Float32, nullptr));
  if (!ds) throw InputError(path + ": cannot create GeoTIFF (" + detail::QuietGdal::last_error() + ")");
  double gt[6] = {s.x0, s.cell, 0, s.y0, 0, -s.cell};
  ds->SetGeoTransform(gt);
  if (!s.crs.empty()) {
    OGRSpatialReference srs;
    if (srs.SetFromUserInput(s.crs.c_str()) != OGRERR_NONE) throw InputError("faux DTM: bad CRS " + s.crs);
    ds->SetSpatialRef(&srs);
  }
  if (s.pixel_is_point) ds->SetMetadataItem("AREA_OR_POINT", "Point");
  std::vector<float> z(size_t(s.nx) * size_t(s.ny));
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx; ++i) {
      const double x = s.x0 + (i + 0.5) * s.cell, y = s.y0 - (j + 0.5) * s.cell;
      double v = faux_elevation(s, x, y);
      if (s.nodata && s.hole.contains(x, y)) v = *s.nodata;
      z[size_t(j) * size_t(s.nx) + size_t(i)] = float(v);
    }
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (s.nodata) band->SetNoDataValue(*s.nodata);
  if (band->RasterIO(GF_Write, 0, 0, s.nx, s.ny, z.data(), s.nx, s.ny, GDT_Float32, 0, 0) != CE_None)
    throw InputError(path + ": writing the faux DTM failed (" + detail::QuietGdal::last_error() + ")");
  return path;
}

}  // namespace sekiryu::terrain
