#include "server/websocket_endpoint.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include <civetweb.h>
#include <spdlog/spdlog.h>

#include "server/websocket_codec.h"

namespace cave {
namespace {

// The descriptor of the connection `info` describes: the IPv4 TCP socket whose local
// port is the listener's and whose peer is the client; -1 if there is none.
int FindSocket(const mg_request_info& info) {
  std::error_code ec;
  // Increments with an error code: descriptors come and go while other threads run.
  for (std::filesystem::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    char* rest = nullptr;
    const long fd = std::strtol(name.c_str(), &rest, 10);
    if (rest == name.c_str() || *rest != '\0') continue;
    sockaddr_in local{}, peer{};
    socklen_t local_size = sizeof local, peer_size = sizeof peer;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &local_size) != 0 ||
        local.sin_family != AF_INET || ntohs(local.sin_port) != info.server_port) {
      continue;
    }
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &peer_size) != 0 ||
        peer.sin_family != AF_INET || ntohs(peer.sin_port) != info.remote_port) {
      continue;
    }
    char address[INET_ADDRSTRLEN] = "";
    if (inet_ntop(AF_INET, &peer.sin_addr, address, sizeof address) &&
        std::string(address) == info.remote_addr) {
      return static_cast<int>(fd);
    }
  }
  return -1;
}

// Makes `fd` a stand-in that reads end-of-stream at once (one end of a socket pair whose
// other end is closed). False if the system refused.
bool ReplaceWithClosedStream(int fd) {
  int pair[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) return false;
  close(pair[1]);
  const bool ok = dup3(pair[0], fd, O_CLOEXEC) == fd;
  close(pair[0]);
  return ok;
}

}  // namespace

WebSocketEndpoint::WebSocketEndpoint(Open open) : open_(std::move(open)) {}

void WebSocketEndpoint::Attach(mg_context* context, const char* path) {
  mg_set_websocket_handler(context, path, nullptr, &OnReady, &OnData, nullptr, this);
}

void WebSocketEndpoint::OnReady(mg_connection* conn, void* self) {
  auto* endpoint = static_cast<WebSocketEndpoint*>(self);
  const mg_request_info* info = mg_get_request_info(conn);
  const int fd = info ? FindSocket(*info) : -1;
  const int mine = fd < 0 ? -1 : fcntl(fd, F_DUPFD_CLOEXEC, 0);
  if (mine < 0 || !ReplaceWithClosedStream(fd)) {
    if (mine >= 0) close(mine);
    spdlog::error("websocket: cannot take over the connection's socket");
    return;  // OnData ends it at its first frame
  }
  if (!endpoint->open_(mine)) {
    const std::string goodbye = WebSocketCloseFrame();
    [[maybe_unused]] const ssize_t sent = send(mine, goodbye.data(), goodbye.size(), MSG_NOSIGNAL);
    close(mine);
  }
}

int WebSocketEndpoint::OnData(mg_connection*, int, char*, size_t, void*) {
  // Only reached when the takeover failed, or for frames sent before the 101 answer:
  // civetweb closes the connection.
  return 0;
}

}  // namespace cave
