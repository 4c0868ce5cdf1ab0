#pragma once
// Private to libpost's GDAL products: one driver registration, GDAL's own messages captured
// instead of printed, and GDAL's last message appended to ours.
#include <cpl_error.h>
#include <gdal_priv.h>

#include <mutex>
#include <string>

namespace sekiryu::post::detail {

inline void gdal_init() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// "what: <GDAL's last message>", or "what" when GDAL left none.
inline std::string gdal_error(const std::string& what) {
  const char* msg = CPLGetLastErrorMsg();
  return what + (msg && *msg ? std::string(": ") + msg : std::string());
}

// While alive, GDAL errors are kept (CPLGetLastErrorMsg) rather than written to stderr.
class QuietGdal {
 public:
  QuietGdal() { CPLPushErrorHandler(CPLQuietErrorHandler); CPLErrorReset(); }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

}  // namespace sekiryu::post::detail
