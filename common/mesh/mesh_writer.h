// Mesh files for inspection in ordinary tools (MeshLab, Blender) and for round trips in
// tests and tools.
//
// PLY (the default) is binary little endian:
//   ply
//   format binary_little_endian 1.0
//   element vertex N
//   property float x / y / z            (then nx / ny / nz when the mesh has normals)
//   element face F
//   property list uchar int vertex_indices
//   end_header
// followed by N records of 3 (or 6) float32 and F records of uchar 3 + 3 int32. Floats
// are the doubles rounded to nearest, so positions on the lattice or on a fixed-point
// grid up to 2^24 survive exactly.
//
// OBJ (when the path ends in ".obj") is text: "v x y z", "vn x y z" when normals are
// present, then "f a b c" or "f a//a b//b c//c" with 1-based indices. Numbers are the
// shortest decimal that reads back as the same double.
//
// Thread safety: the functions share no state; concurrent calls on different paths are
// safe.
#pragma once

#include <string>

#include "common/base/expected.h"
#include "common/mesh/mesh.h"

namespace cave {

// Writes `mesh` to `path`, replacing any file there. On failure returns a reason naming
// the path and what went wrong, and removes a partly written file. Fails without writing when the
// mesh cannot be represented: a normals array of the wrong size, a triangle index >= the vertex
// count, or more than 2^31 - 1 vertices.
Status WriteMesh(const Mesh& mesh, const std::string& path);

// Reads a PLY file in exactly the binary layout above (with or without normals; other
// properties, comments and formats are rejected). On failure (I/O, malformed header,
// wrong size, a face that is not a triangle, an index out of range) returns a reason
// naming the path ("cannot read PATH: why").
Expected<Mesh> ReadPly(const std::string& path);

}  // namespace cave
