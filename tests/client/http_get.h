// A minimal blocking HTTP/1.0 client for the integration tests: GET a path from a
// server on 127.0.0.1 (cave-server's HTTP listener, Prometheus's API), every step
// bounded by one deadline. HTTP/1.0 so that neither side uses chunked transfer
// encoding or keep-alive: the body is everything after the headers until the server
// closes.
//
// Thread safety: free functions, no shared state.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace cave::test {

struct HttpResponse {
  int status = 0;  // 0: no HTTP answer (connection refused, timeout, garbage); see error
  std::string headers, body, error;
};

// `method` `path` to 127.0.0.1:port within `timeout`.
inline HttpResponse HttpRequest(
    uint16_t port, const std::string& method, const std::string& path,
    std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  auto left_ms = [&] {
    return static_cast<int>(std::max<int64_t>(
        0, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count()));
  };
  HttpResponse r;
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    r.error = std::string("socket: ") + std::strerror(errno);
    return r;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string request = method + " " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
  std::string in;
  bool ok = true;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    r.error = std::string("connect: ") + std::strerror(errno);
    ok = false;
  }
  if (ok) {  // wait for the connection, then write the request
    pollfd p{fd, POLLOUT, 0};
    int so_error = 0;
    socklen_t len = sizeof so_error;
    if (::poll(&p, 1, left_ms()) != 1 ||
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &len) != 0 || so_error != 0) {
      r.error = std::string("connect: ") + (so_error ? std::strerror(so_error) : "timeout");
      ok = false;
    }
  }
  while (ok && !request.empty()) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, left_ms()) != 1) {
      r.error = "timeout writing the request";
      ok = false;
      break;
    }
    const ssize_t n = ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    if (n < 0 && errno != EAGAIN) {
      r.error = std::string("send: ") + std::strerror(errno);
      ok = false;
      break;
    }
    if (n > 0) request.erase(0, static_cast<size_t>(n));
  }
  while (ok) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, left_ms()) != 1) {
      r.error = "timeout reading the response";
      ok = false;
      break;
    }
    char buffer[8192];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n == 0) break;
    if (n < 0 && errno != EAGAIN) {
      r.error = std::string("recv: ") + std::strerror(errno);
      ok = false;
      break;
    }
    if (n > 0) in.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  if (!ok) return r;
  const size_t end = in.find("\r\n\r\n");
  int status = 0;
  if (end == std::string::npos || std::sscanf(in.c_str(), "HTTP/1.%*d %d", &status) != 1) {
    r.error = "not an HTTP response: '" + in.substr(0, 80) + "'";
    return r;
  }
  r.status = status;
  r.headers = in.substr(0, end);
  r.body = in.substr(end + 4);
  return r;
}

inline HttpResponse HttpGet(uint16_t port, const std::string& path,
                            std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
  return HttpRequest(port, "GET", path, timeout);
}

// Percent-encoding of a query-string value (RFC 3986 unreserved characters kept).
inline std::string UrlEncode(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out;
}

}  // namespace cave::test
