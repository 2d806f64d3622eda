// Which surface sheets meet at a lattice point: the local rule that makes the voxel
// boundary a 2-manifold (the thesis does not treat this case).
//
// Around lattice point p lie eight voxels, p - 1 + o for offsets o in {0,1}^3; their
// materials form an 8-bit configuration (bit ox | oy << 1 | oz << 2 set = stone). The
// twelve unit faces at p separate pairs of those voxels that differ in one offset bit;
// unit face (a, ou, ov) lies in the plane of axis a through p, on the quadrant
// (ou, ov) of the other two axes u = a+1, v = a+2 (mod 3); its index is a*4 + ou + 2*ov.
//
// Along each of the six half-edges leaving p, four voxels surround the edge. The faces
// around it are paired through the air: each maximal run of air voxels around the edge
// joins the two faces that bound it (air is 6-connected, as in the flood fill, so the
// surface separates what the fill separates). Following these pairings, the surface
// faces at p fall into closed cycles: the fans. Each fan becomes one vertex copy, and
// its copy id is its rank by smallest unit-face index, so every chunk that sees the
// same eight voxels names the vertex alike.
//
// A half-edge whose surrounding voxels alternate stone, air, stone, air carries two
// separate pairs of faces between the same two lattice points; to keep them apart the
// surface gets one vertex per pair at the edge's midpoint (see boundary_mesh.h).
//
// All functions are pure table look-ups, thread-safe.
#pragma once

#include <cstdint>

namespace cave {

inline constexpr int kUnitFacesPerCorner = 12;

// Unit face index of (axis, ou, ov) as above.
constexpr int UnitFaceIndex(int axis, int ou, int ov) {
  return axis * 4 + ou + 2 * ov;
}

// The fan (vertex copy id, 0-based) of unit face `unit_face` at a corner whose eight
// voxels have configuration `config`, or -1 if that unit face is not on the surface.
int CornerFan(uint8_t config, int unit_face);

// Number of fans (vertex copies) at such a corner.
int CornerFanCount(uint8_t config);

// True if the four voxels around the edge alternate stone and air. `ring` holds their
// materials in cyclic order around the edge (bit i = voxel i is stone).
bool IsAlternatingRing(uint8_t ring);

}  // namespace cave
