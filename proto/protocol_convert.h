// The one place where the streaming protocol's protobuf messages (proto/cave/
// protocol.proto) and their plain C++ forms (common/protocol/messages.h) meet.
//
// Parsing is structural only (a parsable message with a kind set); the values are
// checked by whoever acts on them (the server's request handler: coordinates, ids,
// counts). Payloads are untrusted: failures return std::nullopt with a reason.
//
// Thread safety: pure functions.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "common/protocol/messages.h"

namespace cave {

std::optional<protocol::ClientMessage> ParseClientMessage(std::string_view payload,
                                                          std::string* error);
std::string SerializeClientMessage(const protocol::ClientMessage& message);

std::optional<protocol::ServerMessage> ParseServerMessage(std::string_view payload,
                                                          std::string* error);
std::string SerializeServerMessage(const protocol::ServerMessage& message);

// The frame of a Chunk message (frame_codec.h's length prefix, then the ServerMessage)
// up to its mesh bytes: head + chunk.mesh is exactly the frame AppendFrame(
// SerializeServerMessage(chunk)) builds, so a writer can send the cached mesh as a
// second buffer instead of copying it into the frame.
std::string SerializeChunkFrameHead(const protocol::ChunkData& chunk);

}  // namespace cave
