#pragma once
// Time-series tables (gauges, volumes) as CSV and HDF5. Host-only.
#include <string>
#include <vector>

#include "sekiryu/post/files.h"  // temp_path, publish, discard

namespace sekiryu::post {

struct Table {
  std::string name;                          // HDF5 group name
  std::vector<std::string> columns;          // "time_s", "volume_m3", ... (the unit is the suffix)
  std::vector<std::vector<double>> rows;     // one per snapshot, columns.size() values
};

// Each writes the path it is given: a caller stages many files under temp_path() and publishes
// them only when all are written (files.h).
void write_csv(const std::string& tmp_path, const Table& t);
// One group per table holding "data" (rows x columns, float64, chunked + deflate) and the
// attribute "columns" (the names, comma-separated).
void write_h5(const std::string& tmp_path, const std::vector<Table>& tables);

}  // namespace sekiryu::post
