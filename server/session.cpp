#include "server/session.h"

#include <algorithm>
#include <cassert>
#include <functional>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>
#include <asio/post.hpp>
#include <asio/write.hpp>

#include "proto/protocol_convert.h"
#include "server/session_registry.h"
#include "server/structured_log.h"

namespace cave {
namespace {

namespace p = protocol;

// A write batch: enough frames to fill a socket buffer in one system call, few enough
// that write progress (the stall deadline) is measured in small steps.
constexpr size_t kBatchFrames = 64;
constexpr size_t kBatchBytes = 256 * 1024;

std::string Ms(uint32_t ms) {
  return std::to_string(ms) + " ms";
}

// The bytes of a delimited frame's varint length prefix.
size_t PrefixSize(const std::string& frame) {
  size_t n = 0;
  while (n < frame.size() && (static_cast<uint8_t>(frame[n]) & 0x80) != 0) ++n;
  return n + 1;
}

}  // namespace

Session::Session(asio::ip::tcp::socket socket, uint64_t id, const SessionContext& context,
                 Transport transport)
    : socket_(std::move(socket)),
      strand_(socket_.get_executor()),
      timer_(strand_),
      id_(id),
      context_(context),
      transport_(transport),
      decoder_(context.config->max_frame_bytes),
      ws_decoder_(context.config->max_frame_bytes) {
  accepted_ = last_frame_ = last_write_ = Clock::now();
}

Session::~Session() {
  handler_.reset();  // drops its work (RequestHandler::OnClosed)
  context_.registry->Remove(id_);
}

void Session::Start(bool admitted) {
  asio::post(strand_, [self = shared_from_this(), admitted] {
    Poster post = [weak = self->weak_from_this(),
                   strand = self->strand_](std::function<void()> fn) {
      if (auto s = weak.lock()) {
        asio::post(strand, [s = std::move(s), fn = std::move(fn)] { s->RunHandlerTask(fn); });
      }
    };
    self->handler_ = std::make_unique<RequestHandler>(
        *self->context_.config, *self->context_.world, self->id_, self->context_.source,
        static_cast<HandlerOutput*>(self.get()), std::move(post), self->context_.stats);
    std::error_code ignored;
    self->socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
    self->ArmTimer(self->accepted_ +
                   std::chrono::milliseconds(self->context_.config->handshake_timeout_ms));
    self->Read();
    std::error_code peer_ec;
    const auto peer = self->socket_.remote_endpoint(peer_ec);
    LogEvent(spdlog::level::info, "connection_opened",
             {{"connection", self->id_},
              {"peer", peer_ec ? std::string("?")
                               : peer.address().to_string() + ":" + std::to_string(peer.port())},
              {"transport", self->transport_ == Transport::kTcp ? "tcp" : "websocket"},
              {"admitted", admitted}});
    if (!admitted) {
      self->handler_->OnFatal(p::ErrorCode::kServerFull,
                              "the server is at its limit of " +
                                  std::to_string(self->context_.config->max_connections) +
                                  " connections");
    }
  });
}

void Session::RunHandlerTask(const std::function<void()>& fn) {
  if (closed_) return;
  fn();
  // A chunk job that comes back may be the last thing the handler owed the client (an
  // orphan of a cancelled request, after the client's FIN): the connection may be done.
  MaybeFinish();
}

void Session::BeginShutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    if (!self->closed_ && self->handler_) self->handler_->BeginShutdown();
  });
}

void Session::Abort() {
  asio::post(strand_, [self = shared_from_this()] { self->CloseSocket(); });
}

void Session::Send(p::ServerMessage message) {
  if (closed_ || send_shut_) return;
  Frame frame;
  if (const auto* chunk = std::get_if<p::ChunkData>(&message)) {
    frame.head = SerializeChunkFrameHead(*chunk);
    frame.body = chunk->mesh.shared();
    if (transport_ == Transport::kWebSocket) {
      // The same message bytes behind a WebSocket header instead of the varint.
      const size_t prefix = PrefixSize(frame.head);
      const size_t body = frame.body ? frame.body->size() : 0;
      frame.head = WebSocketFrameHead(kWebSocketBinary, frame.head.size() - prefix + body) +
                   frame.head.substr(prefix);
    }
  } else if (transport_ == Transport::kWebSocket) {
    AppendWebSocketFrame(kWebSocketBinary, SerializeServerMessage(message), &frame.head);
  } else {
    AppendFrame(SerializeServerMessage(message), &frame.head);
  }
  queued_bytes_ += frame.size();
  queue_.push_back(std::move(frame));
  if (!writing_) {
    last_write_ = Clock::now();  // the stall deadline counts from here
    Write();
  }
}

void Session::Write() {
  std::vector<asio::const_buffer> buffers;
  size_t bytes = 0, frames = 0;
  for (const Frame& frame : queue_) {
    if (frames == kBatchFrames || (bytes > 0 && bytes + frame.size() > kBatchBytes)) break;
    buffers.push_back(asio::buffer(frame.head));
    if (frame.body && !frame.body->empty()) buffers.push_back(asio::buffer(*frame.body));
    bytes += frame.size();
    ++frames;
  }
  writing_ = true;
  asio::async_write(socket_, buffers,
                    [self = shared_from_this(), frames](const std::error_code& ec, size_t n) {
                      self->OnWrite(ec, n, frames);
                    });
}

void Session::OnWrite(const std::error_code& ec, size_t n, size_t frames) {
  writing_ = false;
  if (closed_) return;
  if (ec) {
    spdlog::debug("connection {}: write failed: {}", id_, ec.message());
    CloseSocket();
    return;
  }
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<ptrdiff_t>(frames));
  queued_bytes_ -= n;
  context_.stats->bytes_sent.fetch_add(n, std::memory_order_relaxed);
  bytes_out_ += n;
  last_write_ = Clock::now();
  if (!queue_.empty()) {
    Write();
  } else if (closing_ && !send_shut_) {
    std::error_code ignored;
    socket_.shutdown(asio::ip::tcp::socket::shutdown_send, ignored);
    send_shut_ = true;
  }
  if (!closing_) handler_->OnSendProgress();
  // Reading resumes once the queue is below the cap (Read pauses above it).
  if (!reading_ && !peer_eof_ && !closed_ &&
      (closing_ || queued_bytes_ < context_.config->max_send_queue_bytes)) {
    Read();
  }
  MaybeFinish();
}

void Session::Close() {
  if (closing_ || closed_) return;
  closing_ = true;
  ArmTimer(Clock::now() + std::chrono::milliseconds(context_.config->close_timeout_ms));
  if (transport_ == Transport::kWebSocket && !send_shut_) {
    // The closing handshake (RFC 6455, 7.1.2): a close frame after the last message.
    Frame frame{WebSocketCloseFrame(), nullptr};
    queued_bytes_ += frame.size();
    queue_.push_back(std::move(frame));
    if (!writing_) Write();
  }
  if (!writing_ && queue_.empty()) {
    std::error_code ignored;
    socket_.shutdown(asio::ip::tcp::socket::shutdown_send, ignored);
    send_shut_ = true;
  }
  if (!reading_ && !peer_eof_) Read();  // discard input until the client closes
  MaybeFinish();
}

void Session::Read() {
  reading_ = true;
  socket_.async_read_some(
      asio::buffer(read_buffer_),
      [self = shared_from_this()](const std::error_code& ec, size_t n) { self->OnRead(ec, n); });
}

void Session::OnRead(const std::error_code& ec, size_t n) {
  reading_ = false;
  if (closed_) return;
  if (ec == asio::error::eof) {
    peer_eof_ = true;
    if (!closing_ && Buffered() > 0) {
      context_.stats->CountBadFrame(BadFrameReason::kTruncated);
      handler_->OnFatal(p::ErrorCode::kBadFrame, "the stream ended inside a frame");
    }
    MaybeFinish();
    return;
  }
  if (ec) {
    spdlog::debug("connection {}: read failed: {}", id_, ec.message());
    CloseSocket();
    return;
  }
  bytes_in_ += n;
  if (!closing_) {
    if (transport_ == Transport::kWebSocket) {
      ws_decoder_.Feed(read_buffer_.data(), n);
    } else {
      decoder_.Feed(read_buffer_.data(), n);
    }
    Decode();
  }
  if (closed_) return;
  if (closing_ || queued_bytes_ < context_.config->max_send_queue_bytes) Read();
}

size_t Session::Buffered() const {
  return transport_ == Transport::kWebSocket ? ws_decoder_.buffered() : decoder_.buffered();
}

WebSocketDecoder::Status Session::NextFrame(std::string* payload, std::string* why,
                                            uint64_t* announced) {
  using Ws = WebSocketDecoder::Status;
  if (transport_ == Transport::kWebSocket) {
    const Ws status = ws_decoder_.Next(payload);
    *why = ws_decoder_.why();
    *announced = ws_decoder_.announced();
    return status;
  }
  *why = "malformed frame length prefix";
  switch (decoder_.Next(payload)) {
    case FrameDecoder::Status::kFrame:
      return Ws::kFrame;
    case FrameDecoder::Status::kTooLarge:
      *announced = decoder_.announced();
      return Ws::kTooLarge;
    case FrameDecoder::Status::kBadLength:
      return Ws::kBadFrame;
    case FrameDecoder::Status::kEmpty:
      return Ws::kEmpty;
    case FrameDecoder::Status::kNeedMore:
      break;
  }
  return Ws::kNeedMore;
}

void Session::Decode() {
  using Ws = WebSocketDecoder::Status;
  const auto now = Clock::now();
  bool extracted = false;
  std::string payload, why;
  uint64_t announced = 0;
  while (!handler_->closed()) {
    const Ws status = NextFrame(&payload, &why, &announced);
    if (status == Ws::kNeedMore) break;
    if (status == Ws::kControl) continue;
    if (status == Ws::kPing) {
      // Answered in order with the messages, after whatever is queued; reading stops
      // while the send queue is over its cap, so a ping flood is bounded like requests.
      if (!closing_ && !send_shut_) {
        Frame pong{std::string(), nullptr};
        AppendWebSocketFrame(kWebSocketPong, payload, &pong.head);
        queued_bytes_ += pong.size();
        queue_.push_back(std::move(pong));
        if (!writing_) Write();
      }
      continue;
    }
    if (status == Ws::kClose) {
      OnPeerClose();
      break;
    }
    if (status == Ws::kFrame) {
      extracted = true;
      last_frame_ = now;
      if (auto message = ParseClientMessage(payload)) {
        handler_->OnMessage(*message);
      } else {
        context_.stats->CountBadFrame(BadFrameReason::kUnparsable);
        handler_->OnBadMessage(message.error());
      }
    } else if (status == Ws::kTooLarge) {
      context_.stats->CountBadFrame(BadFrameReason::kTooLarge);
      handler_->OnFatal(p::ErrorCode::kFrameTooLarge,
                        "a frame of " + std::to_string(announced) + " bytes; the limit is " +
                            std::to_string(context_.config->max_frame_bytes));
    } else if (status == Ws::kBadFrame) {
      context_.stats->CountBadFrame(transport_ == Transport::kTcp ? BadFrameReason::kBadLength
                                                                  : BadFrameReason::kBadHeader);
      handler_->OnFatal(p::ErrorCode::kBadFrame, why);
    } else {
      context_.stats->CountBadFrame(BadFrameReason::kZeroLength);
      handler_->OnFatal(p::ErrorCode::kBadFrame, "zero-length frame");
    }
  }
  if (Buffered() == 0) {
    frame_start_.reset();
  } else if (extracted || !frame_start_) {
    frame_start_ = now;
  }
}

void Session::OnPeerClose() {
  // The client ends the conversation: what it asked for is no longer wanted.
  handler_->OnClosed();
  Close();
}

void Session::ArmTimer(Clock::time_point when) {
  armed_for_ = when;
  timer_.expires_at(when);
  timer_.async_wait([self = shared_from_this()](const std::error_code& ec) {
    if (!ec) self->OnTimer();
  });
}

void Session::OnTimer() {
  const auto now = Clock::now();
  // A wait that completed just before it was re-armed: the newer one is pending.
  if (closed_ || now < armed_for_) return;
  if (closing_) {
    CloseSocket();
    return;
  }
  const ServerConfig& c = *context_.config;
  if (!handler_->handshaken()) {
    handler_->OnFatal(p::ErrorCode::kTimeout, "no Hello within " + Ms(c.handshake_timeout_ms));
    return;
  }
  // Each idle deadline applies only while its condition holds, and the same conditions
  // choose the next wake-up: a deadline that does not apply must not be waited for, or
  // the timer is re-armed in the past and spins (after the client's FIN the quiet
  // deadline no longer applies; while reading is paused, neither does the frame one).
  const auto idle = std::chrono::milliseconds(c.idle_timeout_ms);
  const bool owed = handler_->busy() || !queue_.empty();
  const auto quiet_since = std::max(last_frame_, last_write_);
  const bool write_deadline = writing_;
  // A partial frame counts only while we read: when reading is paused by backpressure,
  // the client's frame is waiting on us.
  const bool frame_deadline = frame_start_ && reading_;
  const bool quiet_deadline = !owed && !frame_start_ && !peer_eof_;
  if (write_deadline && now >= last_write_ + idle) {
    spdlog::info("connection {}: no write progress for {}, closing", id_, Ms(c.idle_timeout_ms));
    CloseSocket();
    return;
  }
  if (frame_deadline && now >= *frame_start_ + idle) {
    handler_->OnFatal(p::ErrorCode::kTimeout,
                      "a frame did not complete within " + Ms(c.idle_timeout_ms));
    return;
  }
  if (quiet_deadline && now >= quiet_since + idle) {
    handler_->OnFatal(p::ErrorCode::kTimeout, "no frame for " + Ms(c.idle_timeout_ms));
    return;
  }
  // With no deadline pending the timer still wakes once per idle timeout to look again:
  // every deadline starts at least one idle timeout after the state that begins it, so
  // none is missed.
  auto next = now + idle;
  if (write_deadline) next = std::min(next, last_write_ + idle);
  if (frame_deadline) next = std::min(next, *frame_start_ + idle);
  if (quiet_deadline) next = std::min(next, quiet_since + idle);
  assert(next > now);
  ArmTimer(next);
}

void Session::MaybeFinish() {
  if (closed_ || !handler_) return;
  const bool flushed = queue_.empty() && !writing_;
  if (closing_ ? (send_shut_ && peer_eof_) : (peer_eof_ && flushed && !handler_->busy())) {
    CloseSocket();
  }
}

void Session::CloseSocket() {
  if (closed_) return;
  closed_ = true;
  std::error_code ignored;
  socket_.close(ignored);
  timer_.cancel();
  if (handler_) handler_->OnClosed();
  context_.registry->Remove(id_);
  nlohmann::ordered_json totals = {
      {"connection", id_},
      {"seconds", std::chrono::duration<double>(Clock::now() - accepted_).count()},
      {"bytes_in", bytes_in_},
      {"bytes_out", bytes_out_}};
  if (handler_) {
    const RequestHandler::Totals& t = handler_->totals();
    totals["requests"] = t.requests;
    totals["chunks_sent"] = t.chunks_sent;
    totals["chunks_skipped"] = t.chunks_skipped;
    totals["errors"] = t.errors;
  }
  LogEvent(spdlog::level::info, "connection_closed", totals);
}

}  // namespace cave
