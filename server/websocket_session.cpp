#include "server/websocket_session.h"

#include <algorithm>
#include <cassert>
#include <utility>

#include <spdlog/spdlog.h>
#include <asio/post.hpp>

#include "proto/protocol_convert.h"

namespace cave {
namespace {

namespace p = protocol;

std::string Ms(uint32_t ms) {
  return std::to_string(ms) + " ms";
}

}  // namespace

WebSocketSession::WebSocketSession(asio::any_io_executor strand, uint64_t id,
                                   const SessionContext& context, WebSocketLink* link)
    : strand_(std::move(strand)), timer_(strand_), id_(id), context_(context), link_(link) {
  accepted_ = last_frame_ = last_write_ = Clock::now();
  writer_ = std::thread([this] { WriterLoop(); });
}

WebSocketSession::~WebSocketSession() {
  {
    std::lock_guard lock(mutex_);
    gone_ = true;
  }
  wake_writer_.notify_all();
  if (writer_.joinable()) writer_.join();
  handler_.reset();  // drops its work (RequestHandler::OnClosed)
  context_.registry->Remove(id_);
}

void WebSocketSession::Start(bool admitted) {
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
    self->ArmTimer(self->accepted_ +
                   std::chrono::milliseconds(self->context_.config->handshake_timeout_ms));
    if (!admitted) {
      self->handler_->OnFatal(p::ErrorCode::kServerFull,
                              "the server is at its limit of " +
                                  std::to_string(self->context_.config->max_connections) +
                                  " connections");
    }
  });
}

bool WebSocketSession::OnFrame(int opcode, bool fin, const char* data, size_t size) {
  if (opcode == kClose) return false;
  if (opcode == kPing || opcode == kPong) return true;
  {
    std::lock_guard lock(mutex_);
    if (closing_ || close_now_ || gone_) return true;  // read and discard while closing
  }
  auto self = shared_from_this();
  const uint32_t cap = context_.config->max_frame_bytes;
  {
    std::lock_guard lock(mutex_);
    ++frames_posted_;
  }
  if (opcode != kBinary || !fin) {
    const std::string why = opcode == kText ? "a text frame (the protocol is binary)"
                            : !fin          ? "a fragmented message (one message per frame)"
                                            : "a continuation frame without a message";
    asio::post(strand_, [self, why] { self->OnFramingError(p::ErrorCode::kBadFrame, why); });
  } else if (size == 0) {
    asio::post(strand_,
               [self] { self->OnFramingError(p::ErrorCode::kBadFrame, "zero-length frame"); });
  } else if (size > cap) {
    const std::string why =
        "a frame of " + std::to_string(size) + " bytes; the limit is " + std::to_string(cap);
    asio::post(strand_, [self, why] { self->OnFramingError(p::ErrorCode::kFrameTooLarge, why); });
  } else {
    asio::post(strand_, [self, payload = std::string(data, size)]() mutable {
      self->OnPayload(std::move(payload));
    });
  }
  // As a TCP session reads on only after handling what it read: wait until the handler
  // has taken the frame, then, for backpressure, while the queue is at its cap (the
  // library reads no further frame meanwhile). Closing releases the wait.
  std::unique_lock lock(mutex_);
  wake_reader_.wait(lock, [&] {
    return (frames_done_ == frames_posted_ &&
            queued_bytes_ < context_.config->max_send_queue_bytes) ||
           closing_ || close_now_ || gone_;
  });
  return true;
}

void WebSocketSession::OnDisconnected() {
  {
    std::lock_guard lock(mutex_);
    gone_ = true;
  }
  wake_writer_.notify_all();
  wake_reader_.notify_all();
  if (writer_.joinable()) writer_.join();  // no link call after this
  asio::post(strand_, [self = shared_from_this()] {
    if (self->closed_) return;
    self->closed_ = true;
    self->timer_.cancel();
    if (self->handler_) self->handler_->OnClosed();
    self->context_.registry->Remove(self->id_);
    spdlog::debug("websocket connection {}: closed", self->id_);
  });
}

void WebSocketSession::BeginShutdown() {
  asio::post(strand_, [self = shared_from_this()] {
    if (!self->closed_ && self->handler_) self->handler_->BeginShutdown();
  });
}

void WebSocketSession::Abort() {
  // Not posted: at the end of a drain the I/O threads may be stopping, and a reader
  // waiting in OnFrame must be released all the same.
  Finish(false);
}

void WebSocketSession::FrameDone() {
  {
    std::lock_guard lock(mutex_);
    ++frames_done_;
  }
  wake_reader_.notify_all();
}

void WebSocketSession::OnPayload(std::string payload) {
  struct Done {
    WebSocketSession* s;
    ~Done() { s->FrameDone(); }
  } done{this};
  if (closed_ || !handler_ || handler_->closed()) return;
  last_frame_ = Clock::now();
  if (auto message = ParseClientMessage(payload)) {
    handler_->OnMessage(*message);
  } else {
    handler_->OnBadMessage(message.error());
  }
}

void WebSocketSession::OnFramingError(p::ErrorCode code, std::string why) {
  if (!closed_ && handler_ && !handler_->closed()) handler_->OnFatal(code, why);
  FrameDone();
}

void WebSocketSession::RunHandlerTask(const std::function<void()>& fn) {
  if (!closed_) fn();
}

void WebSocketSession::Send(p::ServerMessage message) {
  if (closed_) return;
  std::string payload = SerializeServerMessage(message);
  {
    std::lock_guard lock(mutex_);
    if (closing_ || close_now_ || gone_) return;
    if (queue_.empty() && !writing_) last_write_ = Clock::now();  // the stall deadline
    queued_bytes_ += payload.size();
    queue_.push_back(std::move(payload));
  }
  wake_writer_.notify_one();
}

uint64_t WebSocketSession::QueuedBytes() const {
  std::lock_guard lock(mutex_);
  return queued_bytes_;
}

void WebSocketSession::Close() {
  Finish(true);
  ArmTimer(Clock::now() + std::chrono::milliseconds(context_.config->close_timeout_ms));
}

void WebSocketSession::Finish(bool flush) {
  {
    std::lock_guard lock(mutex_);
    if (flush) {
      closing_ = true;
    } else {
      close_now_ = true;
    }
  }
  wake_writer_.notify_all();
  wake_reader_.notify_all();
}

void WebSocketSession::WriterLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_writer_.wait(lock, [&] { return gone_ || close_now_ || closing_ || !queue_.empty(); });
    if (gone_) return;
    if (close_now_ || (closing_ && queue_.empty())) {
      if (!link_closed_) {
        link_closed_ = true;
        lock.unlock();
        link_->Close();
        lock.lock();
      }
      wake_writer_.wait(lock, [&] { return gone_; });
      return;
    }
    // References to a deque's elements survive pushes at its back.
    const std::string& payload = queue_.front();
    writing_ = true;
    lock.unlock();
    const bool ok = link_->SendBinary(payload);
    lock.lock();
    writing_ = false;
    if (!ok) {
      spdlog::debug("websocket connection {}: send failed", id_);
      close_now_ = true;
      continue;
    }
    queued_bytes_ -= payload.size();
    context_.stats->bytes_sent.fetch_add(payload.size(), std::memory_order_relaxed);
    queue_.pop_front();
    last_write_ = Clock::now();
    wake_reader_.notify_all();
    asio::post(strand_, [self = shared_from_this()] { self->AfterWrite(); });
  }
}

void WebSocketSession::AfterWrite() {
  if (closed_ || !handler_ || handler_->closed()) return;
  handler_->OnSendProgress();
}

void WebSocketSession::ArmTimer(Clock::time_point when) {
  armed_for_ = when;
  timer_.expires_at(when);
  timer_.async_wait([self = shared_from_this()](const std::error_code& ec) {
    if (!ec) self->OnTimer();
  });
}

void WebSocketSession::OnTimer() {
  const auto now = Clock::now();
  if (closed_ || now < armed_for_ || !handler_) return;
  bool closing = false, writing = false, queued = false;
  Clock::time_point last_write;
  {
    std::lock_guard lock(mutex_);
    closing = closing_ || close_now_;
    writing = writing_ || !queue_.empty();
    queued = queued_bytes_ > 0;
    last_write = last_write_;
  }
  if (closing) {  // the close timeout passed: stop flushing
    Finish(false);
    return;
  }
  const ServerConfig& c = *context_.config;
  if (!handler_->handshaken()) {
    handler_->OnFatal(p::ErrorCode::kTimeout, "no Hello within " + Ms(c.handshake_timeout_ms));
    return;
  }
  // The deadlines of session.h, less the partial-frame one (the library assembles
  // frames): a stalled write, and quiet with nothing owed.
  const auto idle = std::chrono::milliseconds(c.idle_timeout_ms);
  const bool owed = handler_->busy() || queued;
  const auto quiet_since = std::max(last_frame_, last_write);
  if (writing && now >= last_write + idle) {
    spdlog::info("websocket connection {}: no write progress for {}, closing", id_,
                 Ms(c.idle_timeout_ms));
    Finish(false);
    return;
  }
  if (!owed && now >= quiet_since + idle) {
    handler_->OnFatal(p::ErrorCode::kTimeout, "no frame for " + Ms(c.idle_timeout_ms));
    return;
  }
  auto next = now + idle;
  if (writing) next = std::min(next, last_write + idle);
  if (!owed) next = std::min(next, quiet_since + idle);
  assert(next > now);
  ArmTimer(next);
}

}  // namespace cave
