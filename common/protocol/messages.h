// The streaming protocol's messages as plain C++ values (proto/cave/protocol.proto is
// the wire reference; proto/protocol_convert.h is the one place that converts). Request
// handling, scheduling and the client's logic work on these and never see protobuf or
// sockets.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_key.h"

namespace cave::protocol {

inline constexpr uint32_t kProtocolVersion = 1;

struct Hello {
  uint32_t protocol_version = kProtocolVersion;
  std::string client_name;
};

struct ServerLimits {
  uint32_t max_frame_bytes = 0;
  uint32_t max_chunks_per_request = 0;
  uint32_t max_requests_in_flight = 0;
  uint32_t max_chunks_in_flight = 0;
  uint64_t max_send_queue_bytes = 0;
  uint32_t handshake_timeout_ms = 0;
  uint32_t idle_timeout_ms = 0;
  uint32_t max_connections = 0;
};

struct WorldInfo {
  uint32_t protocol_version = kProtocolVersion;
  uint32_t generator_version = 0;
  uint64_t seed = 0;
  double voxel_size = 0;
  uint32_t chunk_size = 0;
  glm::dvec3 bounds_min{0.0}, bounds_max{0.0}, spawn{0.0};
  ServerLimits limits;
  std::string world_name;
};

struct HeldChunk {
  ChunkKey key;
  uint64_t hash = 0;
};

struct RegionRequest {
  // kNone: the message named neither (answered with BAD_REGION).
  enum class Kind { kBox, kSphere, kNone };
  uint32_t request_id = 0;
  Kind kind = Kind::kBox;
  glm::dvec3 box_min{0.0}, box_max{0.0};  // kBox, metres
  glm::dvec3 centre{0.0};                 // kSphere, metres
  double radius = 0.0;
  std::optional<glm::dvec3> focus;
  std::vector<HeldChunk> held;
};

struct Cancel {
  uint32_t request_id = 0;
};

struct Ping {
  uint64_t nonce = 0;
};

using ClientMessage = std::variant<Hello, RegionRequest, Cancel, Ping>;

struct ChunkData {
  uint32_t request_id = 0;
  ChunkKey key;
  uint64_t hash = 0;
  bool empty = false;
  std::string mesh;  // canonical encoding (common/chunk/chunk_encoding.h)
};

struct RegionComplete {
  uint32_t request_id = 0;
  uint32_t chunks_total = 0;
  uint32_t chunks_sent = 0;
  uint32_t chunks_skipped = 0;
  bool cancelled = false;
};

// Values as in protocol.proto's ErrorCode.
enum class ErrorCode : uint32_t {
  kUnspecified = 0,
  kBadFrame = 1,
  kFrameTooLarge = 2,
  kBadMessage = 3,
  kNotHandshaken = 4,
  kBadProtocolVersion = 5,
  kBadRegion = 6,
  kTooManyChunks = 7,
  kTooManyRequests = 8,
  kDuplicateRequest = 9,
  kTimeout = 10,
  kShuttingDown = 11,
  kServerFull = 12,
  kInternal = 13,
  kUnknownRequest = 14,
  kAlreadyHandshaken = 15,
};

const char* ErrorCodeName(ErrorCode code);

// What an Error is about; values as in protocol.proto's ErrorScope.
enum class ErrorScope : uint32_t {
  kUnspecified = 0,
  kConnection = 1,  // the connection: fatal errors, request_id 0
  kRequest = 2,     // request_id's request is over (or was never opened); no RegionComplete
  kMessage = 3,     // one message was ignored; any open request named by request_id goes on
};

// The scope the server gives an error of `code`: kConnection if `fatal`; kMessage for
// DUPLICATE_REQUEST, UNKNOWN_REQUEST, ALREADY_HANDSHAKEN and BAD_MESSAGE; else kRequest.
ErrorScope ScopeOf(ErrorCode code, bool fatal);

struct Error {
  uint32_t request_id = 0;
  ErrorCode code = ErrorCode::kUnspecified;
  std::string message;
  bool fatal = false;
  ErrorScope scope = ErrorScope::kUnspecified;
};

struct Pong {
  uint64_t nonce = 0;
};

struct Goodbye {
  std::string reason;
};

using ServerMessage = std::variant<WorldInfo, ChunkData, RegionComplete, Error, Pong, Goodbye>;

}  // namespace cave::protocol
