#include "common/surface/vertex_normals.h"

#include <algorithm>

#include <glm/geometric.hpp>

namespace cave {

std::vector<glm::dvec3> ComputeVertexNormals(const Mesh& mesh, NormalWeighting weighting) {
  NormalsScratch scratch;
  std::vector<glm::dvec3> out;
  ComputeVertexNormals(mesh, weighting, &scratch, &out);
  return out;
}

void ComputeVertexNormals(const Mesh& mesh, NormalWeighting weighting, NormalsScratch* scratch,
                          std::vector<glm::dvec3>* out) {
  // Sum in a canonical triangle order (each triangle rotated to start at its smallest
  // index, then sorted), so that a vertex's normal does not depend on the order the
  // triangles were produced in: two chunks holding the same neighbourhood in different
  // orders get the same bits.
  // Bucketed by first index (a counting sort), then each bucket sorted: the same order
  // as sorting the whole list, at linear cost.
  const size_t count = mesh.positions.size();
  std::vector<uint32_t>& start = scratch->start;
  start.assign(count + 1, 0);
  for (const Triangle& t : mesh.triangles) ++start[std::min({t[0], t[1], t[2]}) + 1];
  for (size_t v = 0; v < count; ++v) start[v + 1] += start[v];
  std::vector<Triangle>& order = scratch->order;
  order.resize(mesh.triangles.size());
  std::vector<uint32_t>& fill = scratch->fill;
  fill.assign(start.begin(), start.end() - 1);
  for (Triangle t : mesh.triangles) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    order[fill[t[0]]++] = t;
  }
  for (size_t v = 0; v < count; ++v)
    std::sort(order.begin() + start[v], order.begin() + start[v + 1]);
  RecomputeVertexNormals(mesh.positions, weighting, *scratch, out);
}

void RecomputeVertexNormals(const std::vector<glm::dvec3>& positions, NormalWeighting weighting,
                            const NormalsScratch& scratch, std::vector<glm::dvec3>* out) {
  std::vector<glm::dvec3>& sum = *out;
  sum.assign(positions.size(), glm::dvec3(0.0));
  for (const Triangle& t : scratch.order) {
    const glm::dvec3& a = positions[t[0]];
    const glm::dvec3 cross = glm::cross(positions[t[1]] - a, positions[t[2]] - a);
    const double twice_area = glm::length(cross);
    if (!(twice_area > 0.0)) continue;
    const glm::dvec3 unit = cross / twice_area;
    // Inverse area: unit / area = 2 * unit / twice_area. Area: unit * area.
    const glm::dvec3 w = weighting == NormalWeighting::kInverseArea ? unit * (2.0 / twice_area)
                                                                    : unit * (0.5 * twice_area);
    for (uint32_t v : t) sum[v] += w;
  }
  for (glm::dvec3& n : sum) {
    const double len = glm::length(n);
    n = len > 0.0 ? n / len : glm::dvec3(0.0);
  }
}

}  // namespace cave
