#pragma once
// Time-series tables (gauges, volumes) as CSV and HDF5. Host-only.
#include <string>
#include <vector>

namespace sekiryu::post {

struct Table {
  std::string name;                          // HDF5 group name
  std::vector<std::string> columns;          // "time_s", "volume_m3", ... (the unit is the suffix)
  std::vector<std::vector<double>> rows;     // one per snapshot, columns.size() values
};

// Each writes `<stem>.tmp<ext>`; publish() renames staged files, so a caller can stage many
// files and rename them only when all are written.
void write_csv(const std::string& tmp_path, const Table& t);
// One group per table holding "data" (rows x columns, float64, chunked + deflate) and the
// attribute "columns" (the names, comma-separated).
void write_h5(const std::string& tmp_path, const std::vector<Table>& tables);
std::string temp_path(const std::string& final_path);  // "<dir>/<stem>.tmp<ext>"
void publish(const std::vector<std::string>& finals);   // renames every temp_path(f) to f
void discard(const std::vector<std::string>& finals);   // removes every temp_path(f)

}  // namespace sekiryu::post
