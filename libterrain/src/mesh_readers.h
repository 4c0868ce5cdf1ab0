#pragma once
// Private: the mesh format readers behind read_mesh (mesh_read.cpp: OBJ, STL; mesh_ply.cpp: PLY).
#include <istream>
#include <string>

#include "sekiryu/terrain/mesh.h"

namespace sekiryu::terrain::detail {
void read_obj(std::istream& in, TriMesh& m);
void read_stl(const std::string& bytes, TriMesh& m);
void read_ply(const std::string& bytes, TriMesh& m);
}  // namespace sekiryu::terrain::detail
