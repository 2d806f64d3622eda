#include "common/surface/crack_patch.h"

namespace cave {
namespace {

// An edge's full chain: its first vertex, its interior points, its second vertex.
std::vector<uint32_t> Chain(uint32_t from, const std::vector<uint32_t>& inner, uint32_t to) {
  std::vector<uint32_t> chain;
  chain.reserve(inner.size() + 2);
  chain.push_back(from);
  chain.insert(chain.end(), inner.begin(), inner.end());
  chain.push_back(to);
  return chain;
}

// Fan from `apex` over consecutive pairs of `chain`.
void Fan(uint32_t apex, const std::vector<uint32_t>& chain, std::vector<Triangle>* out) {
  for (size_t i = 0; i + 1 < chain.size(); ++i) out->push_back({apex, chain[i], chain[i + 1]});
}

}  // namespace

void SplitTriangle(uint32_t a, uint32_t b, uint32_t c, const std::vector<uint32_t>& ab,
                   const std::vector<uint32_t>& bc, const std::vector<uint32_t>& ca,
                   std::vector<Triangle>* out) {
  if (ab.empty() && bc.empty() && ca.empty()) {  // most faces: no chains to build
    out->push_back({a, b, c});
    return;
  }
  const std::vector<uint32_t> iab = Chain(a, ab, b);
  const std::vector<uint32_t> ibc = Chain(b, bc, c);
  const std::vector<uint32_t> ica = Chain(c, ca, a);
  if (!bc.empty()) {
    const uint32_t first = ibc[1];
    const uint32_t last = ibc[ibc.size() - 2];
    // Left part: fan from BC's first point over AB (or the single triangle A, B, first).
    Fan(first, iab, out);
    // Middle part: fan from A over BC's interior points.
    for (size_t i = 1; i + 2 < ibc.size(); ++i) out->push_back({a, ibc[i], ibc[i + 1]});
    // Right part: fan from BC's last point over CA (or A, last, C).
    if (!ca.empty()) {
      Fan(last, ica, out);
    } else {
      out->push_back({a, last, c});
    }
  } else if (!ab.empty()) {
    if (!ca.empty()) {
      Fan(iab[1], ica, out);
    } else {
      out->push_back({a, iab[1], c});
    }
    for (size_t i = 1; i + 1 < iab.size(); ++i) out->push_back({c, iab[i], iab[i + 1]});
  } else if (!ca.empty()) {
    Fan(b, ica, out);
  } else {
    out->push_back({a, b, c});
  }
}

}  // namespace cave
