#pragma once
// Closed triangle meshes (boulders) as values: read from OBJ or STL (ASCII or binary), checked
// closed and consistently oriented, with exact mass properties and a point-inside test. Plain
// C++ (no CGAL): the parity of crossings along one ray.
#include <array>
#include <string>
#include <vector>

namespace sekiryu::terrain {

using V3 = std::array<double, 3>;

struct TriMesh {
  std::string file;
  std::vector<V3> v;
  std::vector<std::array<int, 3>> f;  // outward (counter-clockwise seen from outside) after reading
  double volume() const;              // m3 (of the mesh's units)
  V3 centroid() const;
  // Inertia tensor about the centroid for a density of 1 (row-major 3 x 3).
  std::array<double, 9> inertia() const;
  bool contains(const V3& p) const;
  V3 lo() const, hi() const;          // bounding box
};

// Throws InputError naming the file: unreadable, not OBJ/STL (PLY is not read yet), no
// triangles, an open mesh (edges used by one face: the count and one edge in the message), or a
// non-manifold / inconsistently oriented one.
TriMesh read_mesh(const std::string& path);

// Scaled, rotated (yaw about z, then pitch about y, then roll about x, degrees; about the
// centroid) and moved so its centroid lies at `at`.
TriMesh placed(const TriMesh& m, double scale, double yaw_deg, double pitch_deg, double roll_deg, const V3& at);

}  // namespace sekiryu::terrain
