// The one place where the streaming protocol's protobuf messages (proto/cave/
// protocol.proto) and their plain C++ forms (common/protocol/messages.h) meet.
//
// Parsing is structural only (a parsable message with a kind set); the values are
// checked by whoever acts on them (the server's request handler: coordinates, ids,
// counts, levels and masks, so that a bad one gets its request's BAD_REGION). Payloads
// are untrusted: a failure returns the reason ("not a parsable ClientMessage", "Chunk
// with an unknown mesh encoding", ...). Two bounds apply while parsing: a key's level
// above kMaxLevel reads as kMaxLevel + 1 (protocol/messages.h), and at most kMaxLevel + 1
// of a LodPolicy's level starts are read (more are refused by CheckLodPolicy anyway). A
// Chunk (what a client acts on directly) must have level <= kMaxLevel and coarser_mask
// <= kAllNeighbours, else the parse fails.
//
// Chunk frames: SerializeServerMessage and SerializeChunkFrameHead write a Chunk's
// coarser_mask (field 7) before its mesh (field 6), so both give the same bytes; a mask
// of 0 is left out, so level-0 frames are those of protobuf's own serializer.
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
