// libFuzzer target for everything a client's bytes reach before a socket or a worker is
// involved: FrameDecoder -> ParseClientMessage -> RequestHandler, with the handler's
// chunk source and output faked (chunks arrive at once; tests/server/handler_fakes.h).
// Any crash, sanitizer report, failed assertion or leak is a finding; the checks below
// add the handler's own promises: every message it sends serialises and parses back,
// and after a shutdown it is closed with nothing left in flight.
//
// Input layout: byte 0 is control (bit 0: send a valid Hello first, so the fuzzer
// reaches the request rules at once; bits 1-6: the stream is fed in pieces of 1 + that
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

#include "common/protocol/messages.h"
#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"
#include "server/request_handler.h"
#include "server/server_config.h"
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

// A world of [-64, 64]^3 m in 16 m chunks, as in the unit tests.
p::WorldInfo FuzzWorld(const cave::ServerConfig& config) {
  p::WorldInfo w;
  w.seed = 1;
  w.voxel_size = 0.5;
  w.chunk_size = 32;
  w.bounds_min = glm::dvec3(-64);
  w.bounds_max = glm::dvec3(64);
  w.limits = cave::LimitsOf(config);
  w.world_name = "fuzz";
  w.encodings = {cave::MeshEncoding::kMeshopt, cave::MeshEncoding::kRaw};  // as the server's
  return w;
}

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "request_fuzz: %s\n", what);
    std::abort();
  }
}

// Every sent message must round-trip through the wire form.
void CheckSent(const cave::testing::FakeOutput& out, size_t* checked) {
  for (; *checked < out.sent.size(); ++*checked) {
    std::string error;
    const std::string bytes = cave::SerializeServerMessage(out.sent[*checked]);
    const auto back = cave::ParseServerMessage(bytes, &error);
    Check(back.has_value(), "a sent message does not parse back");
    Check(back->index() == out.sent[*checked].index(), "a sent message changed kind");
  }
}

// The chunk source's jobs arrive at once, with a hash that depends on the key only (so
// that held lists can match).
void CompleteJobs(cave::testing::FakeSource* source, cave::testing::FakeStrand* strand) {
  while (!source->jobs.empty()) {
    const cave::ChunkKey k = source->jobs[0].key;
    source->Complete(0, static_cast<uint64_t>(k.x) * 73856093u ^
                            static_cast<uint64_t>(k.y) * 19349663u ^
                            static_cast<uint64_t>(k.z) * 83492791u);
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
  cave::RequestHandler handler(config, FuzzWorld(config), 1, &source, &out, strand.poster(),
                               nullptr);
  cave::FrameDecoder decoder(config.max_frame_bytes);
  size_t checked = 0;
  if (control & 1) handler.OnMessage(p::Hello{});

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
          std::string error;
          if (auto message = cave::ParseClientMessage(payload, &error)) {
            handler.OnMessage(*message);
          } else {
            handler.OnBadMessage(error);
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
      CheckSent(out, &checked);
    }
  }
  out.queued = 0;
  handler.OnSendProgress();
  CompleteJobs(&source, &strand);
  handler.BeginShutdown();
  CompleteJobs(&source, &strand);
  CheckSent(out, &checked);
  Check(handler.closed(), "not closed after shutdown");
  Check(!handler.busy(), "work left after shutdown");
  Check(out.closed, "output not closed after shutdown");
  return 0;
}
