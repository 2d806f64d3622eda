#include "tests/common/world/default_world_spec.h"

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "proto/world_spec_convert.h"

namespace cave::testing {

const WorldSpec& DefaultWorldSpec() {
  static const WorldSpec spec = [] {
    Expected<WorldSpec> loaded = LoadWorldSpec("default");
    if (!loaded) {
      std::fprintf(stderr, "the embedded default world does not load: %s\n",
                   loaded.error().c_str());
      std::abort();
    }
    return *loaded;
  }();
  return spec;
}

}  // namespace cave::testing
