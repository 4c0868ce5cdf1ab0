#pragma once
// ParaView output: one .vtu (XML UnstructuredGrid of vertices, binary appended raw data)
// per snapshot and a .pvd collection that lists them with their times.
#include <string>
#include <utility>
#include <vector>

#include "sekiryu/post/raster.h"
#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

// Writes particles as VTK vertices with point data for every field of the particle list
// (names and units from SEKIRYU_PARTICLE_FIELDS). Written to a temporary name, then renamed.
void write_vtu(const std::string& path, const ParticleSet& p, const SnapshotMeta& meta);

// The terrain as a VTK XML PolyData surface: a vertex at each cell centre of `terrain` (z its
// value), two triangles per 2 x 2 block of cells that all have terrain (kNodata ones are holes),
// point data "elevation" (m). Raw appended binary, written to a temporary name, then renamed.
// Returns the number of triangles.
size_t write_terrain_vtp(const std::string& path, const Raster& terrain);

// Points as VTK XML PolyData vertices with Float32 point data (name, one value per point),
// Float64 points, raw appended binary; `comment` goes into an XML comment at the top (units).
// Written to a temporary name, then renamed.
void write_points_vtp(const std::string& path, const std::vector<Vec3d>& points,
                      const std::vector<std::pair<std::string, std::vector<float>>>& fields,
                      const std::string& comment);

// Keeps the .pvd index of a series up to date; each add() rewrites it atomically.
class PvdSeries {
 public:
  explicit PvdSeries(std::string pvd_path);
  // Continues the index at pvd_path (a restart): keeps its entries at times up to keep_until,
  // the checkpoint's, and appends after them; no file or no entry starts an empty one.
  PvdSeries(std::string pvd_path, double keep_until);
  void add(double time, const std::string& vtu_file_relative);
 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace sekiryu::post
