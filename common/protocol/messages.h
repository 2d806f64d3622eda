// The streaming protocol's messages as plain C++ values (proto/cave/protocol.proto is
// the wire reference; proto/protocol_convert.h is the one place that converts). Request
// handling, scheduling and the client's logic work on these and never see protobuf or
// sockets.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "common/chunk/chunk_codec.h"
#include "common/chunk/chunk_key.h"

namespace cave::protocol {

inline constexpr uint32_t kProtocolVersion = 1;

struct Hello {
  uint32_t protocol_version = kProtocolVersion;
  std::string client_name;
  // Mesh encodings the client decodes, preferred first; raw is always accepted, and an
  // empty list means raw only. Values from the wire may be unknown to this build.
  std::vector<MeshEncoding> encodings{};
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

// GCC 12 at -O2 reports WorldInfo's implicit copy inside ServerMessage (a variant that
// also holds ChunkData's shared buffer) as maybe-uninitialized: a false positive (every
// member has an initializer), silenced for this type only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
struct WorldInfo {
  uint32_t protocol_version = kProtocolVersion;
  uint32_t generator_version = 0;
  uint64_t seed = 0;
  double voxel_size = 0;
  uint32_t chunk_size = 0;
  glm::dvec3 bounds_min{0.0}, bounds_max{0.0}, spawn{0.0};
  ServerLimits limits;
  std::string world_name;
  // Mesh encodings the server sends, raw among them (empty from an older server: raw).
  std::vector<MeshEncoding> encodings{};
  // The world serves level-of-detail requests (LodSupported of its spec,
  // common/chunk/coarse_band.h); false from an older server.
  bool lod_supported = false;
};
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// Levels and masks as read from the wire (proto/protocol_convert.h): a key's level may be
// anything in 0..kMaxLevel + 1 (every wire level above kMaxLevel reads as kMaxLevel + 1)
// and a mask any 32 bits; region_chunks.h refuses the bad ones.
struct HeldChunk {
  ChunkKey key;  // with its level
  uint64_t hash = 0;
  uint32_t coarser_mask = 0;  // chunk_key.h's neighbour bits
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
  // A level-of-detail cover of the region instead of its level-0 chunks: LodPolicy's
  // level_start (common/chunk/lod_cover.h; the focus is `focus` or the region's centre).
  std::optional<std::vector<double>> lod;
  // The explicit form: these keys (with levels) as the cover; replaces the region, so
  // `kind` is then kNone and `lod` empty. Empty: not used.
  std::vector<ChunkKey> keys;
};

struct Cancel {
  uint32_t request_id = 0;
};

struct Ping {
  uint64_t nonce = 0;
};

using ClientMessage = std::variant<Hello, RegionRequest, Cancel, Ping>;

// Immutable bytes shared without copying: a server's chunk messages point into its
// cache. Reads as a const std::string (empty when null). Thread safety: as a
// shared_ptr to const.
class SharedBytes {
 public:
  SharedBytes() = default;
  SharedBytes(std::string bytes)  // NOLINT: implicit, so that a string is bytes
      : bytes_(std::make_shared<const std::string>(std::move(bytes))) {}
  explicit SharedBytes(std::shared_ptr<const std::string> bytes) : bytes_(std::move(bytes)) {}

  const std::string& str() const { return bytes_ ? *bytes_ : Empty(); }
  operator const std::string&() const { return str(); }  // NOLINT: reads as a string
  size_t size() const { return str().size(); }
  const char* data() const { return str().data(); }
  // The buffer itself (for writing without a copy); may be null.
  const std::shared_ptr<const std::string>& shared() const { return bytes_; }
  friend bool operator==(const SharedBytes& a, const SharedBytes& b) { return a.str() == b.str(); }
  friend bool operator==(const SharedBytes& a, const std::string& b) { return a.str() == b; }
  friend bool operator==(const SharedBytes& a, const char* b) { return a.str() == b; }

 private:
  static const std::string& Empty() {
    static const std::string empty;
    return empty;
  }
  std::shared_ptr<const std::string> bytes_;
};

struct ChunkData {
  uint32_t request_id = 0;
  ChunkKey key;
  uint64_t hash = 0;  // of the canonical encoding (common/chunk/chunk_encoding.h)
  bool empty = false;
  SharedBytes mesh;  // the chunk in `encoding` (common/chunk/chunk_codec.h)
  MeshEncoding encoding = MeshEncoding::kRaw;
  // The coarser neighbours the chunk was made for (chunk_key.h's neighbour bits; 0 at
  // level 0 of a plain region). Parsed chunks have level <= kMaxLevel and mask <=
  // kAllNeighbours.
  uint32_t coarser_mask = 0;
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
