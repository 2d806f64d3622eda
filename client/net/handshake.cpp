#include "client/net/handshake.h"

#include <variant>

namespace cave {

namespace p = protocol;

std::optional<p::WorldInfo> Handshake(StreamClient* client, const std::string& client_name,
                                      std::chrono::milliseconds timeout, std::string* error,
                                      MeshEncoding encoding) {
  p::Hello hello{p::kProtocolVersion, client_name};
  if (encoding != MeshEncoding::kRaw) hello.encodings = {encoding, MeshEncoding::kRaw};
  if (!client->Send(hello, timeout, error)) {
    return std::nullopt;
  }
  const StreamClient::Received r = client->Receive(timeout);
  if (r.status != StreamClient::Status::kOk) {
    *error = "no WorldInfo from the server: " + r.error;
    return std::nullopt;
  }
  if (const auto* e = std::get_if<p::Error>(&r.message)) {
    *error = std::string("server error ") + p::ErrorCodeName(e->code) + ": " + e->message;
    return std::nullopt;
  }
  const auto* info = std::get_if<p::WorldInfo>(&r.message);
  if (!info) {
    *error = "the server answered Hello with something other than WorldInfo";
    return std::nullopt;
  }
  if (info->protocol_version != p::kProtocolVersion) {
    *error = "the server speaks protocol version " + std::to_string(info->protocol_version) +
             ", this client " + std::to_string(p::kProtocolVersion);
    return std::nullopt;
  }
  if (!(info->voxel_size > 0) || info->chunk_size == 0) {
    *error = "the server's WorldInfo has no voxel or chunk size";
    return std::nullopt;
  }
  return *info;
}

}  // namespace cave
