// CSV and HDF5 writers for time-series tables.
#include "sekiryu/post/table.h"

#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "format.h"

namespace sekiryu::post {

void write_csv(const std::string& path, const Table& t) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  for (size_t c = 0; c < t.columns.size(); ++c) f << (c ? "," : "") << t.columns[c];
  f << "\n";
  for (const auto& row : t.rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      if (c) f << ",";
      f << detail::num(row[c]);
    }
    f << "\n";
  }
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

void write_h5(const std::string& path, const std::vector<Table>& tables) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot create " + path);
  bool ok = true;
  for (const Table& t : tables) {
    const hid_t g = H5Gcreate2(file, t.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) { ok = false; break; }
    const hsize_t dims[2] = {hsize_t(t.rows.size()), hsize_t(t.columns.size())};
    std::vector<double> flat;
    flat.reserve(dims[0] * dims[1]);
    for (const auto& r : t.rows) flat.insert(flat.end(), r.begin(), r.end());
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    if (dims[0] > 0 && dims[1] > 0) {
      const hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 4096), dims[1]};
      H5Pset_chunk(plist, 2, chunk);
      H5Pset_deflate(plist, 4);
    }
    const hid_t ds = H5Dcreate2(g, "data", H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    if (ds < 0 || (!flat.empty() && H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()) < 0))
      ok = false;
    std::string names;
    for (size_t c = 0; c < t.columns.size(); ++c) names += (c ? "," : "") + t.columns[c];
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, names.size() + 1);
    const hid_t as = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(ds, "columns", str, as, H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0 || H5Awrite(attr, str, names.c_str()) < 0) ok = false;
    H5Aclose(attr); H5Sclose(as); H5Tclose(str);
    H5Dclose(ds); H5Pclose(plist); H5Sclose(space); H5Gclose(g);
    if (!ok) break;
  }
  if (H5Fclose(file) < 0) ok = false;
  if (!ok) throw std::runtime_error("cannot write " + path);
}

}  // namespace sekiryu::post
