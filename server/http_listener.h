// cave-server's HTTP listener (--http-port): GET /metrics, /healthz and /readyz, on
// civetweb (Debian's libcivetweb, a C library with its own small thread pool).
//
// Why civetweb: it serves HTTP, WebSocket upgrades and static files from one listener,
// which the browser viewer needs on the same port; websocketpp 0.8.2 (the other
// well-kept Debian option) does not compile against standalone Asio 1.22 with
// ASIO_NO_DEPRECATED (it uses io_service and the removed strand API) nor as C++20.
// civetweb's threads never touch the server's Asio objects: the routes only read
// thread-safe state (atomics and locked snapshots).
//
// Routes (exact paths; GET and HEAD; other methods 405, unknown paths 404):
//  - /metrics: 200, `metrics()`, Content-Type text/plain; version=0.0.4 (Prometheus);
//  - /healthz: 200 "ok" if `not_alive()` is empty, else 503 with that reason
//              (liveness: the server's event loop still turns);
//  - /readyz:  200 "ready" if `not_ready()` is empty, else 503 with that reason
//              (startup, draining after SIGTERM: readiness).
//  - /ws:      a WebSocket upgrade, if `open_websocket` is set: the cave protocol for
//              browsers (protocol.proto, Transport); the upgraded socket is handed to
//              `open_websocket` (websocket_endpoint.h), so WebSocket connections hold
//              no civetweb thread and count against the server's max_connections like
//              TCP ones;
//  - any other path, if `web_root` is set: the file of that name under web_root
//              ("/" is index.html), or 404. Only regular files below web_root are
//              served (no "..", no directory listings, nothing executed).
// Responses carry Content-Length and close the connection (no keep-alive: scrapes and
// probes are seconds apart, and the viewer is two files).
//
// Thread safety: Start and Stop from one thread; the route callbacks run on civetweb's
// threads, concurrently, until Stop returns.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "common/base/expected.h"
#include "server/websocket_endpoint.h"

struct mg_context;
struct mg_connection;

namespace cave {

class HttpListener {
 public:
  struct Routes {
    std::function<std::string()> metrics;    // the exposition text
    std::function<std::string()> not_ready;  // empty when ready
    std::function<std::string()> not_alive;  // empty when alive
    std::string web_root;                    // static files; empty: none
    WebSocketEndpoint::Open open_websocket;  // /ws sessions; null: no /ws
  };

  explicit HttpListener(Routes routes);
  // Stop().
  ~HttpListener();

  HttpListener(const HttpListener&) = delete;
  HttpListener& operator=(const HttpListener&) = delete;

  // Listens on host:port (an IPv4 address; port 0 for any free one) and starts
  // answering. A failure saying why if the address is bad or cannot be bound.
  Status Start(const std::string& host, uint16_t port);
  // The bound port (the real one for port 0); 0 before Start.
  uint16_t port() const { return port_; }
  // Closes the listener after the requests being answered; idempotent. Takes up to
  // 2 s: civetweb's accepting thread polls its sockets in 2 s quanta (a compile-time
  // constant of the library) and notices the stop only at the end of one.
  void Stop();

 private:
  static int Handle(mg_connection* conn, void* self);
  int Answer(mg_connection* conn);
  // Sends the file under web_root named by `path`, or 404; returns the status.
  int ServeFile(mg_connection* conn, std::string_view path, bool head);

  const Routes routes_;
  std::unique_ptr<WebSocketEndpoint> websocket_;
  mg_context* context_ = nullptr;
  uint16_t port_ = 0;
};

}  // namespace cave
