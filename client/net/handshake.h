// The opening of a streaming session: Hello, then the server's WorldInfo, checked for
// the protocol version and a usable voxel and chunk size; every streaming command
// (fetch, load, record, replay) opens with it.
//
// Thread safety: as StreamClient (one thread per client).
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "client/net/stream_client.h"
#include "common/protocol/messages.h"

namespace cave {

// Sends Hello{kProtocolVersion, client_name} on the connected `client`, asking for
// chunks in `encoding` (raw asks for nothing: an old client's Hello), and waits at most
// `timeout` for the answer. The WorldInfo, or std::nullopt with *error: no answer, a
// server Error, another message, another protocol version, or no voxel/chunk size. A
// server that does not offer `encoding` sends raw; each chunk says which it carries.
std::optional<protocol::WorldInfo> Handshake(StreamClient* client, const std::string& client_name,
                                             std::chrono::milliseconds timeout, std::string* error,
                                             MeshEncoding encoding = MeshEncoding::kRaw);

}  // namespace cave
