// The /ws endpoint on civetweb (the HTTP listener's library): civetweb answers the
// WebSocket upgrade of GET /ws, then the endpoint takes the connection's socket away from
// civetweb and hands it to the server, which serves it as a Session with
// Transport::kWebSocket (session.h) on its own I/O threads, like a TCP connection.
//
// Why not civetweb's own WebSocket loop (1.15, Debian's libcivetweb): it assembles a
// whole frame before the data callback sees it (allocating what the header announces, up
// to 2 GiB), it retries a half-sent frame's payload read for ever (no frame deadline),
// and it holds one of its worker threads per connection for the connection's life. None
// of that can be changed through its API, and the API does not expose the socket. So, in
// the ready callback (after the 101 answer is sent, before civetweb reads any frame):
//  - the socket is found among the process's descriptors by its addresses (the local
//    port and the peer's address and port from mg_get_request_info: one connection has
//    them all), and duplicated for the server;
//  - civetweb's descriptor is replaced (dup3) by one end of a socket pair whose other end
//    is closed: civetweb's loop reads end-of-stream at once, calls the close callback and
//    closes that stand-in, and its worker thread is free again. The real socket is never
//    shut down or closed by civetweb.
// A client must not send frames before it has the 101 answer (RFC 6455, 4.1; browsers do
// not): bytes civetweb read together with the upgrade request are not seen by the
// session. If the socket cannot be found (not expected: the descriptor is open while the
// callback runs) the connection is closed by civetweb at its first frame.
//
// Thread safety: Attach once, before the listener serves; the callbacks run on
// civetweb's threads, and `open` is called on them.
#pragma once

#include <functional>

struct mg_context;
struct mg_connection;

namespace cave {

class WebSocketEndpoint {
 public:
  // Takes over an upgraded connection's socket `fd` (the callee owns it from then on).
  // False: refused (the server is stopping); the endpoint then sends a close frame and
  // closes fd itself.
  using Open = std::function<bool(int fd)>;

  explicit WebSocketEndpoint(Open open);

  // Serves upgrades of `path` on `context`. The endpoint must outlive mg_stop(context).
  void Attach(mg_context* context, const char* path);

 private:
  static void OnReady(mg_connection* conn, void* self);
  static int OnData(mg_connection* conn, int bits, char* data, size_t size, void* self);

  const Open open_;
};

}  // namespace cave
