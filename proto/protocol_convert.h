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

}  // namespace cave
