// The one place where the streaming protocol's protobuf messages (proto/cave/
// protocol.proto) and their plain C++ forms (common/protocol/messages.h) meet.
//
// Parsing is structural only (a parsable message with a kind set); the values are
// checked by whoever acts on them (the server's request handler: coordinates, ids,
// counts). Payloads are untrusted: a failure returns the reason ("not a parsable
// ClientMessage", "Chunk with an unknown mesh encoding", ...).
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>

#include "common/base/expected.h"
#include "common/protocol/messages.h"

namespace cave {

Expected<protocol::ClientMessage> ParseClientMessage(std::string_view payload);
std::string SerializeClientMessage(const protocol::ClientMessage& message);

Expected<protocol::ServerMessage> ParseServerMessage(std::string_view payload);
std::string SerializeServerMessage(const protocol::ServerMessage& message);

// The frame of a Chunk message (frame_codec.h's length prefix, then the ServerMessage)
// up to its mesh bytes: head + chunk.mesh is exactly the frame AppendFrame(
// SerializeServerMessage(chunk)) builds, so a writer can send the cached mesh as a
// second buffer instead of copying it into the frame.
std::string SerializeChunkFrameHead(const protocol::ChunkData& chunk);

}  // namespace cave
