// The one place that knows both the protobuf world spec (proto/cave/world.proto) and the
// domain one (common/world/world_spec.h), plus loading specs from text.
//
// Everything read is untrusted: every spec returned has passed CheckWorldSpec, so
// NaN, infinities, out-of-range numbers and unknown enum values are rejected with a
// message saying which field is wrong.
//
// All functions are pure apart from LoadWorldSpec's file read; call them from any thread.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "cave/world.pb.h"
#include "common/base/expected.h"
#include "common/world/world_spec.h"

namespace cave {

// World files larger than this are rejected unread (a spec is a few kB; the cap bounds
// memory and parse time for hostile input).
inline constexpr size_t kMaxWorldFileBytes = size_t{4} << 20;

// The domain spec of `proto`, field by field: an absent optional field leaves the
// domain default of WorldSpec (whose values world.proto documents), and absent seeds
// stay unset for ResolveDefaults (world_spec.h) to derive. Beyond copying, only what
// the file form itself means: a present layout message enables the layout unless it
// says `enabled: false`, and a cylinder's axis of any finite non-zero length is
// normalised (unless already of unit length to 1e-12, so that specs round-trip bit for
// bit); absent, it is (0, 1, 0). speleothems.seed is left at its default (the file form
// has no such field; chambers use their own seeds). Fails, saying which field is wrong,
// for a primitive without a shape, an unknown noise kind, a zero or non-finite cylinder
// axis, or a spec that fails CheckWorldSpec (then with CheckWorldSpec's reason).
Expected<WorldSpec> WorldSpecFromProto(const pb::WorldSpec& proto);

// The protobuf form of `spec`, every field written explicitly (the optional seeds only
// if set), so that WorldSpecFromProto(WorldSpecToProto(s)) == s for any s that passes
// CheckWorldSpec and whose speleothems.seed is SpeleothemParams' default.
pb::WorldSpec WorldSpecToProto(const WorldSpec& spec);

// Parses the text format of pb::WorldSpec (google::protobuf::TextFormat) and converts it.
// Failures name the line and column (1-based), e.g. "line 3, column 7: Expected ...";
// unknown fields are errors.
Expected<WorldSpec> ParseWorldSpecText(const std::string& text);

// "default": the built-in world (proto/default_world.textproto, compiled in); anything
// else: the path of a text-format spec file of at most kMaxWorldFileBytes. Failure
// reasons start with the path ("FILE: cannot open: No such file or directory",
// "FILE: line 2, ...").
Expected<WorldSpec> LoadWorldSpec(const std::string& name_or_path);

// The text of the built-in default world.
std::string_view DefaultWorldText();

}  // namespace cave
