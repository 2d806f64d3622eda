#include "client/net/handshake.h"

#include <variant>

namespace cave {

namespace p = protocol;

Expected<p::WorldInfo> Handshake(StreamClient* client, const std::string& client_name,
                                 std::chrono::milliseconds timeout, MeshEncoding encoding) {
  p::Hello hello{p::kProtocolVersion, client_name};
  if (encoding != MeshEncoding::kRaw) hello.encodings = {encoding, MeshEncoding::kRaw};
  if (Status sent = client->Send(hello, timeout); !sent) return Unexpected(sent.error());
  const StreamClient::Received r = client->Receive(timeout);
  if (r.status != StreamClient::Status::kOk) {
    return Unexpected("no WorldInfo from the server: " + r.error);
  }
  if (const auto* e = std::get_if<p::Error>(&r.message)) {
    return Unexpected(std::string("server error ") + p::ErrorCodeName(e->code) + ": " + e->message);
  }
  const auto* info = std::get_if<p::WorldInfo>(&r.message);
  if (!info) {
    return Unexpected("the server answered Hello with something other than WorldInfo");
  }
  if (info->protocol_version != p::kProtocolVersion) {
    return Unexpected("the server speaks protocol version " +
                      std::to_string(info->protocol_version) + ", this client " +
                      std::to_string(p::kProtocolVersion));
  }
  if (!(info->voxel_size > 0) || info->chunk_size == 0) {
    return Unexpected("the server's WorldInfo has no voxel or chunk size");
  }
  return *info;
}

}  // namespace cave
