// The opening of a streaming session: Hello, then the server's WorldInfo, checked for
// the protocol version and a usable voxel and chunk size; every streaming command
// (fetch, load, record, replay) opens with it.
//
// Thread safety: as StreamClient (one thread per client).
#pragma once

#include <chrono>
#include <string>

#include "client/net/stream_client.h"
#include "common/base/expected.h"
#include "common/protocol/messages.h"

namespace cave {

// Sends Hello{kProtocolVersion, client_name} on the connected `client`, asking for
// chunks in `encoding` (raw asks for nothing: an old client's Hello), and waits at most
// `timeout` for the answer. The WorldInfo, or the reason there is none: the Hello could
// not be sent (StreamClient::Send's reason), no answer, a server Error, another message,
// another protocol version, or no voxel/chunk size. A server that does not offer
// `encoding` sends raw; each chunk says which it carries.
Expected<protocol::WorldInfo> Handshake(StreamClient* client, const std::string& client_name,
                                        std::chrono::milliseconds timeout,
                                        MeshEncoding encoding = MeshEncoding::kRaw);

}  // namespace cave
