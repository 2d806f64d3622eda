// The embedded default world (proto/default_world.textproto) for the tests of common/,
// so that they test the world the programs run rather than a copy of it in C++.
//
// common/ cannot read protobuf, and neither can the tests that include this header: the
// loader (default_world_spec.cpp) is a library of its own in tests/CMakeLists.txt that
// links cave_proto privately, so only it sees proto/ headers.
#pragma once

#include "common/world/world_spec.h"

namespace cave::testing {

// The default world as LoadWorldSpec("default") returns it (seeds not yet resolved:
// World::Build resolves them), loaded on the first call. Thread-safe. Aborts the test
// program with a message if the embedded text does not load, which only a broken build
// can cause.
const WorldSpec& DefaultWorldSpec();

}  // namespace cave::testing
