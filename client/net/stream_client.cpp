#include "client/net/stream_client.h"

#include <fcntl.h>

#include <charconv>

#include <asio/connect.hpp>
#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/read.hpp>
#include <asio/write.hpp>

#include "proto/frame_codec.h"
#include "proto/protocol_convert.h"

namespace cave {

using asio::ip::tcp;

Expected<HostPort> ParseHostPort(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    return Unexpected("expected HOST:PORT, got '" + text + "'");
  }
  unsigned value = 0;
  const char* first = text.data() + colon + 1;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (first == last || ec != std::errc() || ptr != last || value == 0 || value > 65535) {
    return Unexpected("bad port in '" + text + "' (expected 1..65535)");
  }
  return HostPort{text.substr(0, colon), static_cast<uint16_t>(value)};
}

// Blocking operations with deadlines in the manner of Asio's blocking_tcp_client
// example: start an asynchronous operation, run the io_context for at most the
// timeout, and if the operation is still pending cancel it and run until its handler
// has seen the cancellation (so no handler outlives the call).
struct StreamClient::Impl {
  explicit Impl(const Options& o) : options(o), decoder(o.max_frame_bytes) {}

  // Runs until the pending operation completes or `timeout` passes. Returns false on
  // timeout, after cancelling the operation.
  bool Run(std::chrono::milliseconds timeout) {
    io.restart();
    io.run_for(timeout);
    if (io.stopped()) return true;
    std::error_code ignored;
    socket.cancel(ignored);
    io.run();
    return false;
  }

  void CloseSocket() {
    std::error_code ignored;
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
  }

  Options options;
  asio::io_context io;
  tcp::socket socket{io};
  FrameDecoder decoder;
  std::string read_buffer = std::string(64 * 1024, '\0');
  uint64_t bytes_received = 0;
};

StreamClient::StreamClient() : StreamClient(Options{}) {}
StreamClient::StreamClient(const Options& options) : impl_(std::make_unique<Impl>(options)) {}
StreamClient::~StreamClient() = default;

Status StreamClient::Connect(const std::string& host, uint16_t port,
                             std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  m.CloseSocket();
  m.decoder = FrameDecoder(m.options.max_frame_bytes);
  std::error_code ec;
  tcp::endpoint endpoint;
  const asio::ip::address address =
      asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (!ec) {
    endpoint = tcp::endpoint(address, port);
  } else {
    tcp::resolver resolver(m.io);
    const auto results = resolver.resolve(host, std::to_string(port), ec);
    if (ec || results.empty()) {
      return Unexpected("cannot resolve '" + host + "': " + (ec ? ec.message() : "no address"));
    }
    endpoint = results.begin()->endpoint();
  }
  m.socket.open(endpoint.protocol(), ec);
  if (ec) {
    return Unexpected("cannot open a socket: " + ec.message());
  }
  // Not inherited by programs the caller starts (tests spawn processes while holding
  // connections; an inherited descriptor would keep a "closed" connection open).
  ::fcntl(m.socket.native_handle(), F_SETFD, FD_CLOEXEC);
  if (m.options.receive_buffer_bytes > 0) {
    m.socket.set_option(tcp::socket::receive_buffer_size(m.options.receive_buffer_bytes), ec);
  }
  std::error_code result = asio::error::would_block;
  m.socket.async_connect(endpoint, [&](const std::error_code& e) { result = e; });
  const std::string where = host + ":" + std::to_string(port);
  if (!m.Run(timeout)) {
    m.CloseSocket();
    return Unexpected("connecting to " + where + " timed out");
  }
  if (result) {
    m.CloseSocket();
    return Unexpected("cannot connect to " + where + ": " + result.message());
  }
  m.socket.set_option(tcp::no_delay(true), ec);
  return OkStatus();
}

Status StreamClient::Send(const protocol::ClientMessage& message,
                          std::chrono::milliseconds timeout) {
  std::string frame;
  AppendFrame(SerializeClientMessage(message), &frame);
  return SendBytes(frame, timeout);
}

Status StreamClient::SendBytes(std::string_view bytes, std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  if (!m.socket.is_open()) {
    return Unexpected("not connected");
  }
  std::error_code result = asio::error::would_block;
  asio::async_write(m.socket, asio::buffer(bytes.data(), bytes.size()),
                    [&](const std::error_code& e, size_t) { result = e; });
  if (!m.Run(timeout)) {
    m.CloseSocket();
    return Unexpected("sending timed out");
  }
  if (result) {
    m.CloseSocket();
    return Unexpected("sending failed: " + result.message());
  }
  return OkStatus();
}

StreamClient::Received StreamClient::Receive(std::chrono::milliseconds timeout) {
  Impl& m = *impl_;
  Received out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::string payload;
    switch (m.decoder.Next(&payload)) {
      case FrameDecoder::Status::kFrame: {
        Expected<protocol::ServerMessage> message = ParseServerMessage(payload);
        if (!message) {
          out.error = message.error();
          out.status = Status::kBadMessage;
          return out;
        }
        out.status = Status::kOk;
        out.message = std::move(*message);
        return out;
      }
      case FrameDecoder::Status::kTooLarge:
        m.CloseSocket();
        out.status = Status::kBadFrame;
        out.error = "the server announced a frame of " + std::to_string(m.decoder.announced()) +
                    " bytes (limit " + std::to_string(m.options.max_frame_bytes) + ")";
        return out;
      case FrameDecoder::Status::kBadLength:
      case FrameDecoder::Status::kEmpty:
        m.CloseSocket();
        out.status = Status::kBadFrame;
        out.error = "the server sent a malformed frame";
        return out;
      case FrameDecoder::Status::kNeedMore:
        break;
    }
    if (!m.socket.is_open()) {
      out.status = Status::kError;
      out.error = "not connected";
      return out;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      out.status = Status::kTimeout;
      out.error = "no message within " + std::to_string(timeout.count()) + " ms";
      return out;
    }
    std::error_code result = asio::error::would_block;
    size_t got = 0;
    m.socket.async_read_some(asio::buffer(m.read_buffer), [&](const std::error_code& e, size_t n) {
      result = e;
      got = n;
    });
    const bool completed = m.Run(std::chrono::ceil<std::chrono::milliseconds>(deadline - now));
    // A read that completed with data just as the deadline passed still counts.
    if (got > 0) {
      m.decoder.Feed(m.read_buffer.data(), got);
      m.bytes_received += got;
    }
    if (!completed) continue;  // the deadline check above reports the timeout
    if (result == asio::error::eof) {
      m.CloseSocket();
      out.status = Status::kClosed;
      out.error = m.decoder.buffered() > 0 ? "the server closed the connection mid-frame"
                                           : "the server closed the connection";
      return out;
    }
    if (result) {
      m.CloseSocket();
      out.status = Status::kError;
      out.error = "receiving failed: " + result.message();
      return out;
    }
  }
}

void StreamClient::ShutdownSend() {
  std::error_code ignored;
  impl_->socket.shutdown(tcp::socket::shutdown_send, ignored);
}

void StreamClient::Close() {
  impl_->CloseSocket();
}

bool StreamClient::connected() const {
  return impl_->socket.is_open();
}

uint64_t StreamClient::bytes_received() const {
  return impl_->bytes_received;
}

}  // namespace cave
