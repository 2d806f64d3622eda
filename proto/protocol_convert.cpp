#include "proto/protocol_convert.h"

#include <algorithm>

#include "cave/protocol.pb.h"

namespace cave {
namespace {

namespace p = protocol;

glm::dvec3 FromPb(const pb::Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
void ToPb(const glm::dvec3& v, pb::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}
// A wire level above kMaxLevel reads as kMaxLevel + 1 (messages.h): it fits the int32
// of ChunkKey, whoever acts on it refuses it, and it cannot wrap to a valid level.
ChunkKey FromPb(const pb::ChunkKey& k) {
  const uint32_t level = std::min<uint32_t>(k.level(), kMaxLevel + 1);
  return {k.x(), k.y(), k.z(), static_cast<int32_t>(level)};
}
void ToPb(const ChunkKey& k, pb::ChunkKey* out) {
  out->set_x(k.x);
  out->set_y(k.y);
  out->set_z(k.z);
  // A negative level (no such key) goes out as above kMaxLevel, never as a valid one.
  out->set_level(k.level < 0 ? kMaxLevel + 1 : static_cast<uint32_t>(k.level));
}

// Level starts beyond this many are not copied: CheckLodPolicy refuses more than
// kMaxLevel anyway, so a hostile list costs nothing beyond its parse.
constexpr int kMaxLevelStarts = kMaxLevel + 1;

// At most this many encodings of a Hello or WorldInfo are read: a real list names a
// few, and the cap bounds what a hostile one costs.
constexpr int kMaxEncodings = 16;

template <typename Repeated>
std::vector<MeshEncoding> EncodingsOf(const Repeated& values) {
  std::vector<MeshEncoding> out;
  for (int i = 0; i < values.size() && i < kMaxEncodings; ++i) {
    out.push_back(static_cast<MeshEncoding>(values.Get(i)));
  }
  return out;
}

pb::MeshEncoding ToPb(MeshEncoding e) {
  return static_cast<pb::MeshEncoding>(e);
}

// Every field but the mesh (SerializeChunkFrameHead writes the mesh after these, so a
// chunk's frame is the same whichever way it is built).
void FillChunk(const p::ChunkData& c, pb::Chunk* out) {
  out->set_request_id(c.request_id);
  ToPb(c.key, out->mutable_key());
  out->set_hash(c.hash);
  out->set_empty(c.empty);
  out->set_encoding(ToPb(c.encoding));
  out->set_coarser_mask(c.coarser_mask);
}

void AppendVarint(uint64_t v, std::string* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<char>(v));
}

// The ServerMessage of `chunk` up to its mesh bytes (no frame length). Chunk's fields in
// field-number order but the mesh (field 6) last, after the coarser mask (field 7, only
// present when not 0: then the order is protobuf's own): the head ends with the mesh
// field's tag and length.
std::string ChunkMessageHead(const p::ChunkData& chunk) {
  pb::Chunk fields;
  FillChunk(chunk, &fields);
  std::string chunk_head = fields.SerializeAsString();
  const size_t mesh = chunk.mesh.size();
  if (mesh > 0) {
    chunk_head.push_back(static_cast<char>((6 << 3) | 2));  // field 6, length-delimited
    AppendVarint(mesh, &chunk_head);
  }
  const size_t chunk_size = chunk_head.size() + mesh;
  std::string head;
  head.reserve(16 + chunk_head.size());
  head.push_back(static_cast<char>((2 << 3) | 2));  // ServerMessage field 2, length-delimited
  AppendVarint(chunk_size, &head);
  head += chunk_head;
  return head;
}

}  // namespace

Expected<p::ClientMessage> ParseClientMessage(std::string_view payload) {
  pb::ClientMessage m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Unexpected("not a parsable ClientMessage");
  }
  switch (m.kind_case()) {
    case pb::ClientMessage::kHello:
      return p::ClientMessage(p::Hello{m.hello().protocol_version(), m.hello().client_name(),
                                       EncodingsOf(m.hello().encodings())});
    case pb::ClientMessage::kRegion: {
      const pb::RegionRequest& r = m.region();
      p::RegionRequest out;
      out.request_id = r.request_id();
      if (r.has_box()) {
        out.kind = p::RegionRequest::Kind::kBox;
        out.box_min = FromPb(r.box().min());
        out.box_max = FromPb(r.box().max());
      } else if (r.has_sphere()) {
        out.kind = p::RegionRequest::Kind::kSphere;
        out.centre = FromPb(r.sphere().centre());
        out.radius = r.sphere().radius();
      } else {
        out.kind = p::RegionRequest::Kind::kNone;  // BAD_REGION, with the request's id
      }
      if (r.has_focus()) out.focus = FromPb(r.focus());
      out.held.reserve(static_cast<size_t>(r.held_size()));
      for (const pb::HeldChunk& h : r.held()) {
        out.held.push_back({FromPb(h.key()), h.hash(), h.coarser_mask()});
      }
      if (r.has_lod()) {
        const auto& starts = r.lod().level_start();
        out.lod.emplace(starts.begin(), starts.begin() + std::min(starts.size(), kMaxLevelStarts));
      }
      out.keys.reserve(static_cast<size_t>(r.keys_size()));
      for (const pb::ChunkKey& k : r.keys()) out.keys.push_back(FromPb(k));
      return p::ClientMessage(std::move(out));
    }
    case pb::ClientMessage::kCancel:
      return p::ClientMessage(p::Cancel{m.cancel().request_id()});
    case pb::ClientMessage::kPing:
      return p::ClientMessage(p::Ping{m.ping().nonce()});
    case pb::ClientMessage::KIND_NOT_SET:
      break;
  }
  return Unexpected("ClientMessage with no known kind");
}

std::string SerializeClientMessage(const p::ClientMessage& message) {
  pb::ClientMessage m;
  struct Visitor {
    pb::ClientMessage* m;
    void operator()(const p::Hello& h) const {
      m->mutable_hello()->set_protocol_version(h.protocol_version);
      m->mutable_hello()->set_client_name(h.client_name);
      for (MeshEncoding e : h.encodings) m->mutable_hello()->add_encodings(ToPb(e));
    }
    void operator()(const p::RegionRequest& r) const {
      pb::RegionRequest* out = m->mutable_region();
      out->set_request_id(r.request_id);
      if (r.kind == p::RegionRequest::Kind::kBox) {
        ToPb(r.box_min, out->mutable_box()->mutable_min());
        ToPb(r.box_max, out->mutable_box()->mutable_max());
      } else if (r.kind == p::RegionRequest::Kind::kSphere) {
        ToPb(r.centre, out->mutable_sphere()->mutable_centre());
        out->mutable_sphere()->set_radius(r.radius);
      }
      if (r.focus) {
        ToPb(*r.focus, out->mutable_focus());
      }
      for (const p::HeldChunk& h : r.held) {
        pb::HeldChunk* held = out->add_held();
        ToPb(h.key, held->mutable_key());
        held->set_hash(h.hash);
        held->set_coarser_mask(h.coarser_mask);
      }
      if (r.lod) {
        pb::LodPolicy* lod = out->mutable_lod();
        for (double d : *r.lod) lod->add_level_start(d);
      }
      for (const ChunkKey& k : r.keys) ToPb(k, out->add_keys());
    }
    void operator()(const p::Cancel& c) const { m->mutable_cancel()->set_request_id(c.request_id); }
    void operator()(const p::Ping& ping) const { m->mutable_ping()->set_nonce(ping.nonce); }
  };
  std::visit(Visitor{&m}, message);
  return m.SerializeAsString();
}

Expected<p::ServerMessage> ParseServerMessage(std::string_view payload) {
  pb::ServerMessage m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Unexpected("not a parsable ServerMessage");
  }
  switch (m.kind_case()) {
    case pb::ServerMessage::kWorldInfo: {
      const pb::WorldInfo& w = m.world_info();
      p::WorldInfo out;
      out.protocol_version = w.protocol_version();
      out.generator_version = w.generator_version();
      out.seed = w.seed();
      out.voxel_size = w.voxel_size();
      out.chunk_size = w.chunk_size();
      out.bounds_min = FromPb(w.bounds_min());
      out.bounds_max = FromPb(w.bounds_max());
      out.spawn = FromPb(w.spawn());
      const pb::ServerLimits& l = w.limits();
      out.limits = {l.max_frame_bytes(),        l.max_chunks_per_request(),
                    l.max_requests_in_flight(), l.max_chunks_in_flight(),
                    l.max_send_queue_bytes(),   l.handshake_timeout_ms(),
                    l.idle_timeout_ms(),        l.max_connections()};
      out.world_name = w.world_name();
      out.encodings = EncodingsOf(w.encodings());
      out.lod_supported = w.lod_supported();
      return p::ServerMessage(std::move(out));
    }
    case pb::ServerMessage::kChunk: {
      const pb::Chunk& c = m.chunk();
      const auto encoding = static_cast<MeshEncoding>(c.encoding());
      if (!IsKnownMeshEncoding(encoding)) {
        return Unexpected("Chunk with an unknown mesh encoding");
      }
      if (c.key().level() > static_cast<uint32_t>(kMaxLevel)) {
        return Unexpected("Chunk of level " + std::to_string(c.key().level()) +
                          "; levels go up to " + std::to_string(kMaxLevel));
      }
      if (c.coarser_mask() > kAllNeighbours) {
        return Unexpected("Chunk with coarser mask " + std::to_string(c.coarser_mask()) +
                          " beyond the 26 neighbour bits");
      }
      return p::ServerMessage(p::ChunkData{c.request_id(), FromPb(c.key()), c.hash(), c.empty(),
                                           c.mesh(), encoding, c.coarser_mask()});
    }
    case pb::ServerMessage::kComplete: {
      const pb::RegionComplete& c = m.complete();
      return p::ServerMessage(p::RegionComplete{c.request_id(), c.chunks_total(), c.chunks_sent(),
                                                c.chunks_skipped(), c.cancelled()});
    }
    case pb::ServerMessage::kError: {
      const pb::Error& e = m.error();
      return p::ServerMessage(p::Error{e.request_id(), static_cast<p::ErrorCode>(e.code()),
                                       e.message(), e.fatal(),
                                       static_cast<p::ErrorScope>(e.scope())});
    }
    case pb::ServerMessage::kPong:
      return p::ServerMessage(p::Pong{m.pong().nonce()});
    case pb::ServerMessage::kGoodbye:
      return p::ServerMessage(p::Goodbye{m.goodbye().reason()});
    case pb::ServerMessage::KIND_NOT_SET:
      break;
  }
  return Unexpected("ServerMessage with no known kind");
}

std::string SerializeServerMessage(const p::ServerMessage& message) {
  // A chunk with a mask has its field 7 before the mesh (field 6), an order protobuf's
  // serializer does not write: the frame head's builder writes it, then the mesh.
  if (const auto* c = std::get_if<p::ChunkData>(&message); c && c->coarser_mask != 0) {
    return ChunkMessageHead(*c) + c->mesh.str();
  }
  pb::ServerMessage m;
  struct Visitor {
    pb::ServerMessage* m;
    void operator()(const p::WorldInfo& w) const {
      pb::WorldInfo* out = m->mutable_world_info();
      out->set_protocol_version(w.protocol_version);
      out->set_generator_version(w.generator_version);
      out->set_seed(w.seed);
      out->set_voxel_size(w.voxel_size);
      out->set_chunk_size(w.chunk_size);
      ToPb(w.bounds_min, out->mutable_bounds_min());
      ToPb(w.bounds_max, out->mutable_bounds_max());
      ToPb(w.spawn, out->mutable_spawn());
      pb::ServerLimits* l = out->mutable_limits();
      l->set_max_frame_bytes(w.limits.max_frame_bytes);
      l->set_max_chunks_per_request(w.limits.max_chunks_per_request);
      l->set_max_requests_in_flight(w.limits.max_requests_in_flight);
      l->set_max_chunks_in_flight(w.limits.max_chunks_in_flight);
      l->set_max_send_queue_bytes(w.limits.max_send_queue_bytes);
      l->set_handshake_timeout_ms(w.limits.handshake_timeout_ms);
      l->set_idle_timeout_ms(w.limits.idle_timeout_ms);
      l->set_max_connections(w.limits.max_connections);
      out->set_world_name(w.world_name);
      for (MeshEncoding e : w.encodings) out->add_encodings(ToPb(e));
      out->set_lod_supported(w.lod_supported);
    }
    void operator()(const p::ChunkData& c) const {
      pb::Chunk* out = m->mutable_chunk();
      FillChunk(c, out);
      out->set_mesh(c.mesh.str());
    }
    void operator()(const p::RegionComplete& c) const {
      pb::RegionComplete* out = m->mutable_complete();
      out->set_request_id(c.request_id);
      out->set_chunks_total(c.chunks_total);
      out->set_chunks_sent(c.chunks_sent);
      out->set_chunks_skipped(c.chunks_skipped);
      out->set_cancelled(c.cancelled);
    }
    void operator()(const p::Error& e) const {
      pb::Error* out = m->mutable_error();
      out->set_request_id(e.request_id);
      out->set_code(static_cast<pb::ErrorCode>(e.code));
      out->set_message(e.message);
      out->set_fatal(e.fatal);
      out->set_scope(static_cast<pb::ErrorScope>(e.scope));
    }
    void operator()(const p::Pong& pong) const { m->mutable_pong()->set_nonce(pong.nonce); }
    void operator()(const p::Goodbye& g) const { m->mutable_goodbye()->set_reason(g.reason); }
  };
  std::visit(Visitor{&m}, message);
  return m.SerializeAsString();
}

std::string SerializeChunkFrameHead(const p::ChunkData& chunk) {
  const std::string message_head = ChunkMessageHead(chunk);
  std::string head;
  head.reserve(8 + message_head.size());
  AppendVarint(message_head.size() + chunk.mesh.size(), &head);
  head += message_head;
  return head;
}

}  // namespace cave
