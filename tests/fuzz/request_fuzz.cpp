// libFuzzer target for everything a client's bytes reach before a socket or a worker is
// involved: FrameDecoder -> ParseClientMessage -> RequestHandler, with the handler's
// chunk source and output faked (chunks arrive at once; tests/server/handler_fakes.h).
// Any crash, sanitizer report, failed assertion or leak is a finding; the checks below
// add the handler's own promises: every message it sends serialises and parses back,
// and after a shutdown it is closed with nothing left in flight. And server and client
// must agree: every request the handler accepts gets the client's RegionReceiver
// (client/region_receiver.h, built by the same chunk-set rule), which must accept every
// chunk, RegionComplete and Error the handler sends for it, with no violation.
//
// Input layout: byte 0 is control (bit 0: send a valid Hello asking for meshopt chunks
// first, so the fuzzer reaches the request rules at once; a Hello in the stream asks
// for whatever its bytes say; bits 1-6: the stream is fed in pieces of 1 + that
// many bytes, to exercise frames split across reads; bit 7: the send queue alternates
// between empty and full after every frame, to exercise backpressure). The rest is the
// byte stream from the client.
//
// Seeds: tests/fuzz/corpus/request_fuzz. Run: scripts/run-fuzz.sh [SECONDS] (builds the
// `fuzz` preset).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <google/protobuf/stubs/logging.h>

#include <map>

#include "client/region_receiver.h"
#include "common/protocol/messages.h"
#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"
#include "server/request_handler.h"
#include "server/server_config.h"
#include "tests/common/protocol/small_world_info.h"
#include "tests/server/handler_fakes.h"

namespace {

namespace p = cave::protocol;

// Small limits, so that the fuzzer reaches every one of them with short inputs.
cave::ServerConfig FuzzConfig() {
  cave::ServerConfig c;
  c.max_frame_bytes = 4096;
  c.max_chunks_per_request = 64;
  c.max_requests_in_flight = 4;
  c.max_chunks_in_flight = 8;
  c.max_send_queue_bytes = 4096;
  return c;
}

// A world of [-64, 64]^3 m in 16 m chunks, as in the unit tests, serving levels of
// detail (so that policies, explicit keys and masks reach the cover rules).
p::WorldInfo FuzzWorld(const cave::ServerConfig& config) {
  p::WorldInfo w = cave::test::SmallWorldInfo();
  w.seed = 1;
  w.lod_supported = true;
  w.limits = cave::LimitsOf(config);
  w.world_name = "fuzz";
  return w;
}

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "request_fuzz: %s\n", what);
    std::abort();
  }
}

// The client's receivers of the requests the handler accepted, by id.
using Receivers = std::map<uint32_t, cave::RegionReceiver>;

// Every sent message must round-trip through the wire form, and what belongs to a
// request must satisfy that request's receiver.
void CheckSent(const cave::testing::FakeOutput& out, size_t* checked, Receivers* receivers) {
  for (; *checked < out.sent.size(); ++*checked) {
    const p::ServerMessage& m = out.sent[*checked];
    const std::string bytes = cave::SerializeServerMessage(m);
    const auto back = cave::ParseServerMessage(bytes);
    Check(back.has_value(), "a sent message does not parse back");
    Check(back->index() == m.index(), "a sent message changed kind");
    cave::RegionReceiver::Outcome o;
    uint32_t id = 0;
    if (const auto* chunk = std::get_if<p::ChunkData>(&m)) {
      id = chunk->request_id;
      auto it = receivers->find(id);
      Check(it != receivers->end(), "a chunk for a request that is not open");
      o = it->second.OnChunk(*chunk);
    } else if (const auto* done = std::get_if<p::RegionComplete>(&m)) {
      id = done->request_id;
      auto it = receivers->find(id);
      Check(it != receivers->end(), "a RegionComplete for a request that is not open");
      o = it->second.OnComplete(*done);
    } else if (const auto* e = std::get_if<p::Error>(&m)) {
      if (e->fatal) {
        receivers->clear();  // the connection ends, and with it every request
        continue;
      }
      auto it = receivers->find(e->request_id);
      if (it == receivers->end()) continue;
      id = e->request_id;
      o = it->second.OnError(*e);
    } else {
      continue;
    }
    if (o.violation()) {
      std::fprintf(stderr, "request_fuzz: the client's receiver says: %s\n", o.message.c_str());
      std::abort();
    }
    if (receivers->at(id).ended()) receivers->erase(id);
  }
}

// After the handler took a RegionRequest: a receiver for it if the handler accepted it
// (sent no request-scoped Error about it). The shared rule must accept it too.
void TrackRequest(const p::RegionRequest& request, const p::WorldInfo& world,
                  const cave::ServerConfig& config, const cave::testing::FakeOutput& out,
                  size_t first_new, Receivers* receivers) {
  for (size_t i = first_new; i < out.sent.size(); ++i) {
    const auto* e = std::get_if<p::Error>(&out.sent[i]);
    // Refused (or a duplicate id), or the connection ended (e.g. no Hello yet).
    if (e && (e->request_id == request.request_id || e->fatal)) return;
  }
  auto receiver = cave::RegionReceiver::Create(request, world, config.max_chunks_per_request);
  if (!receiver) {
    std::fprintf(stderr, "request_fuzz: the server accepted what the client refuses: %s\n",
                 receiver.error().c_str());
    std::abort();
  }
  receivers->insert_or_assign(request.request_id, std::move(*receiver));
}

// The chunk source's jobs arrive at once, with a hash that depends on the key only (so
// that held lists can match).
void CompleteJobs(cave::testing::FakeSource* source, cave::testing::FakeStrand* strand) {
  while (!source->jobs.empty()) {
    // Real empty chunks: their hash depends on the key only, so held lists can match.
    source->CompleteValid(0, 32, 0);
  }
  strand->Run();
}

}  // namespace

// Protobuf logs every string field with invalid UTF-8 it rejects; at fuzzing rates that
// is noise (the rejection itself is what is tested: BAD_MESSAGE).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const cave::ServerConfig config = FuzzConfig();
  const uint8_t control = data[0];
  const size_t piece = 1 + ((control >> 1) & 63);
  const bool toggle_queue = (control & 0x80) != 0;

  cave::testing::FakeSource source;
  cave::testing::FakeOutput out;
  cave::testing::FakeStrand strand;
  const p::WorldInfo world = FuzzWorld(config);
  cave::RequestHandler handler(config, world, 1, &source, &out, strand.poster(), nullptr);
  Receivers receivers;
  cave::FrameDecoder decoder(config.max_frame_bytes);
  size_t checked = 0;
  if (control & 1)
    handler.OnMessage(p::Hello{p::kProtocolVersion, "", {cave::MeshEncoding::kMeshopt}});

  size_t frames = 0;
  for (size_t at = 1; at < size && !handler.closed(); at += piece) {
    decoder.Feed(reinterpret_cast<const char*>(data) + at, std::min(piece, size - at));
    std::string payload;
    for (bool more = true; more && !handler.closed();) {
      switch (decoder.Next(&payload)) {
        case cave::FrameDecoder::Status::kNeedMore:
          more = false;
          break;
        case cave::FrameDecoder::Status::kFrame: {
          if (auto message = cave::ParseClientMessage(payload)) {
            const size_t first_new = out.sent.size();
            handler.OnMessage(*message);
            if (const auto* r = std::get_if<p::RegionRequest>(&*message)) {
              TrackRequest(*r, world, config, out, first_new, &receivers);
            }
          } else {
            handler.OnBadMessage(message.error());
          }
          break;
        }
        case cave::FrameDecoder::Status::kTooLarge:
          handler.OnFatal(p::ErrorCode::kFrameTooLarge, "too large");
          break;
        case cave::FrameDecoder::Status::kBadLength:
        case cave::FrameDecoder::Status::kEmpty:
          handler.OnFatal(p::ErrorCode::kBadFrame, "bad frame");
          break;
      }
      if (toggle_queue) {
        out.queued = (++frames & 1) ? config.max_send_queue_bytes : 0;
        handler.OnSendProgress();
      }
      CompleteJobs(&source, &strand);
      CheckSent(out, &checked, &receivers);
    }
  }
  out.queued = 0;
  handler.OnSendProgress();
  CompleteJobs(&source, &strand);
  handler.BeginShutdown();
  CompleteJobs(&source, &strand);
  CheckSent(out, &checked, &receivers);
  Check(handler.closed(), "not closed after shutdown");
  Check(!handler.busy(), "work left after shutdown");
  Check(out.closed, "output not closed after shutdown");
  Check(receivers.empty(), "a request the handler accepted never ended");
  return 0;
}
