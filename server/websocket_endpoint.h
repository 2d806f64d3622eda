// The /ws endpoint on civetweb (the HTTP listener's library): it upgrades GET /ws to a
// WebSocket and gives each connection a WebSocketSession (websocket_session.h) through
// a WebSocketLink over civetweb's connection.
//
// civetweb runs each WebSocket connection on one of its worker threads for the
// connection's whole life (its read loop calls OnFrame), so the listener needs a
// worker per connection: at most `max_connections` are upgraded at once, further
// upgrade requests are refused (the browser sees a failed connection). Writes go out
// from the session's writer thread through mg_websocket_write, which civetweb
// serialises per connection; a write blocks at most the listener's request timeout.
//
// Thread safety: Attach once, before the listener serves; the callbacks run on
// civetweb's threads.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>

#include "server/websocket_session.h"

struct mg_context;
struct mg_connection;

namespace cave {

class WebSocketEndpoint {
 public:
  // Makes the session of a new connection (null: refuse it, the server is stopping).
  using Open = std::function<std::shared_ptr<WebSocketSession>(WebSocketLink*)>;

  WebSocketEndpoint(Open open, size_t max_connections);

  // Serves upgrades of `path` on `context`. The endpoint must outlive mg_stop(context).
  void Attach(mg_context* context, const char* path);

  size_t max_connections() const { return max_; }
  size_t live() const { return live_.load(); }

 private:
  static int OnConnect(const mg_connection* conn, void* self);
  static void OnReady(mg_connection* conn, void* self);
  static int OnData(mg_connection* conn, int bits, char* data, size_t size, void* self);
  static void OnClose(const mg_connection* conn, void* self);

  const Open open_;
  const size_t max_;
  std::atomic<size_t> live_{0};  // connections between ready and close
};

}  // namespace cave
