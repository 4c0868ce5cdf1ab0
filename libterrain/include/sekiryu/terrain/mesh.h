#pragma once
// Closed triangle meshes (boulders) as values: read from OBJ, STL or PLY (ASCII or binary), checked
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

// Throws InputError naming the file: unreadable, not OBJ/STL/PLY, truncated or malformed, no
// triangles, an open mesh (edges used by one face: the count and one edge in the message), or a
// non-manifold / inconsistently oriented one.
TriMesh read_mesh(const std::string& path);

// Scaled, rotated (yaw about z, then pitch about y, then roll about x, degrees; about the
// centroid) and moved so its centroid lies at `at`.
TriMesh placed(const TriMesh& m, double scale, double yaw_deg, double pitch_deg, double roll_deg, const V3& at);

// An ellipsoid with semi-axes (a, b, c) along x, y, z centred on the origin: an icosahedron
// subdivided `subdivisions` times (20 * 4^s faces; 3: 1280 faces, 642 vertices), its vertices
// on the ellipsoid, outward. The default scattered boulder.
TriMesh ellipsoid_mesh(double a, double b, double c, int subdivisions = 3);

// Twice the largest distance from the centroid to a vertex: the diameter of the smallest
// sphere about the centroid that holds the mesh (a sphere's or ellipsoid's longest axis).
double bounding_diameter(const TriMesh& m);

}  // namespace sekiryu::terrain
