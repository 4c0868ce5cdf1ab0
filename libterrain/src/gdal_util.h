#pragma once
// Private GDAL helpers: one registration, GDAL's own messages captured instead of printed.
#include <cpl_error.h>
#include <gdal_priv.h>

#include <mutex>
#include <string>

namespace sekiryu::terrain::detail {

inline void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// While alive, GDAL errors are kept (last_error()) rather than written to stderr.
class QuietGdal {
 public:
  QuietGdal() { CPLErrorReset(); CPLPushErrorHandler(CPLQuietErrorHandler); }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
  static std::string last_error() {
    const char* m = CPLGetLastErrorMsg();
    return m && *m ? std::string(m) : std::string("no detail from GDAL");
  }
};

}  // namespace sekiryu::terrain::detail
