#include "client/render/cutaway_block.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cave::render {
namespace {

constexpr double kBlockMargin = 0.05;  // of the largest side of the bounding box

}  // namespace

Cut MakeCut(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& toward_eye) {
  Cut cut;
  cut.axis = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(toward_eye[i]) > std::fabs(toward_eye[cut.axis])) cut.axis = i;
  }
  cut.normal = glm::dvec3(0.0);
  cut.normal[cut.axis] = toward_eye[cut.axis] >= 0 ? 1.0 : -1.0;
  const double centre = (lo[cut.axis] + hi[cut.axis]) / 2.0;
  cut.offset = cut.normal[cut.axis] * centre;
  const glm::dvec3 size = hi - lo;
  const double margin = kBlockMargin * std::max({size.x, size.y, size.z});
  cut.block_lo = lo - margin;
  cut.block_hi = hi + margin;
  (cut.normal[cut.axis] > 0 ? cut.block_hi : cut.block_lo)[cut.axis] = centre;
  return cut;
}

void AddBlock(const Cut& cut, const View& view, SampleBuffers* buffers) {
  for (int y = 0; y < buffers->height; ++y) {
    for (int x = 0; x < buffers->width; ++x) {
      const glm::dvec3 ray = view.Ray(x + 0.5, y + 0.5);
      double enter = 0, leave = std::numeric_limits<double>::infinity();
      glm::dvec3 face(0.0);
      bool hit = true;
      for (int i = 0; i < 3 && hit; ++i) {
        if (ray[i] == 0) {
          hit = view.eye[i] >= cut.block_lo[i] && view.eye[i] <= cut.block_hi[i];
          continue;
        }
        const double t_lo = (cut.block_lo[i] - view.eye[i]) / ray[i];
        const double t_hi = (cut.block_hi[i] - view.eye[i]) / ray[i];
        const double near = std::min(t_lo, t_hi);
        if (near > enter) {
          enter = near;
          face = glm::dvec3(0.0);
          face[i] = ray[i] > 0 ? -1.0 : 1.0;
        }
        leave = std::min(leave, std::max(t_lo, t_hi));
        hit = enter <= leave;
      }
      if (!hit || !(enter > 0)) continue;
      const size_t index = buffers->Index(x, y);
      const bool through_cut = face == cut.normal;
      if (through_cut && !std::isinf(buffers->depth[index]) && !buffers->stone[index]) continue;
      buffers->depth[index] = static_cast<float>(enter);
      buffers->normal[index] = glm::vec3(face);
      buffers->line[index] = 0;
      buffers->stone[index] = 1;
    }
  }
}

}  // namespace cave::render
