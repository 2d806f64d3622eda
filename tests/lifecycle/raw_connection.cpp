#include "tests/lifecycle/raw_connection.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cave::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Server frames are chunks of at most a few hundred kilobytes; anything announcing more
// than this is a broken stream.
constexpr uint64_t kMaxServerFrame = 64ull << 20;

int MsUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
  return left < 0 ? 0 : static_cast<int>(left);
}

}  // namespace

RawConnection::~RawConnection() {
  Close();
}

bool RawConnection::Connect(uint16_t port, std::string* error) {
  Close();
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    *error = std::string("connect: ") + std::strerror(errno);
    Close();
    return false;
  }
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  buffer_.clear();
  return true;
}

std::string RawConnection::Frame(const pb::ClientMessage& message) {
  const std::string body = message.SerializeAsString();
  std::string frame;
  for (uint64_t n = body.size();; n >>= 7) {
    if (n < 0x80) {
      frame.push_back(static_cast<char>(n));
      break;
    }
    frame.push_back(static_cast<char>((n & 0x7f) | 0x80));
  }
  return frame + body;
}

bool RawConnection::SendBytes(std::string_view bytes, milliseconds timeout) {
  if (fd_ < 0) return false;
  const auto deadline = Clock::now() + timeout;
  while (!bytes.empty()) {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, MsUntil(deadline)) <= 0) return false;
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

RawConnection::Status RawConnection::Fill(Clock::time_point deadline) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, MsUntil(deadline));
  if (ready == 0) return Status::kTimeout;
  if (ready < 0) return errno == EINTR ? Status::kTimeout : Status::kReset;
  char chunk[64 * 1024];
  const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
  if (n == 0) return Status::kClosed;
  if (n < 0) return errno == EINTR || errno == EAGAIN ? Status::kTimeout : Status::kReset;
  buffer_.append(chunk, static_cast<size_t>(n));
  bytes_received_ += static_cast<uint64_t>(n);
  return Status::kOk;
}

RawConnection::Status RawConnection::Receive(pb::ServerMessage* out, milliseconds timeout) {
  if (fd_ < 0) return Status::kClosed;
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    // A complete varint (at most 10 bytes) and that many bytes after it?
    uint64_t length = 0;
    size_t prefix = 0;
    bool complete = false;
    for (int shift = 0; prefix < buffer_.size() && prefix < 10; shift += 7) {
      const auto byte = static_cast<uint8_t>(buffer_[prefix++]);
      length |= static_cast<uint64_t>(byte & 0x7f) << shift;
      if ((byte & 0x80) == 0) {
        complete = true;
        break;
      }
    }
    if (!complete && prefix == 10) return Status::kBadFrame;
    if (complete && length > kMaxServerFrame) return Status::kBadFrame;
    if (complete && buffer_.size() - prefix >= length) {
      const bool parsed = out->ParseFromArray(buffer_.data() + prefix, static_cast<int>(length));
      buffer_.erase(0, prefix + length);
      return parsed ? Status::kOk : Status::kBadFrame;
    }
    const Status s = Fill(deadline);
    if (s == Status::kClosed && !buffer_.empty()) return Status::kBadFrame;
    if (s != Status::kOk) return s;
  }
}

bool RawConnection::DrainUntilClosed(milliseconds timeout) {
  if (fd_ < 0) return true;
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    buffer_.clear();
    const Status s = Fill(deadline);
    if (s == Status::kClosed || s == Status::kReset) return true;
    if (s == Status::kTimeout) return false;
  }
}

void RawConnection::ShutdownWrite() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

void RawConnection::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void RawConnection::Reset() {
  if (fd_ < 0) return;
  const linger l{1, 0};
  ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  Close();
}

}  // namespace cave::test
