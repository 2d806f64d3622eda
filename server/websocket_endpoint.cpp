#include "server/websocket_endpoint.h"

#include <string>
#include <utility>

#include <civetweb.h>
#include <spdlog/spdlog.h>

namespace cave {
namespace {

// Close status 1000 (normal closure), big endian (RFC 6455, 5.5.1).
constexpr char kNormalClosure[] = {'\x03', '\xe8'};

class CivetLink : public WebSocketLink {
 public:
  explicit CivetLink(mg_connection* conn) : conn_(conn) {}

  bool SendBinary(const std::string& payload) override {
    return mg_websocket_write(conn_, MG_WEBSOCKET_OPCODE_BINARY, payload.data(), payload.size()) >
           0;
  }
  void Close() override {
    mg_websocket_write(conn_, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, kNormalClosure,
                       sizeof kNormalClosure);
    // For a server connection inside its WebSocket loop this only sets the flag that
    // ends the loop (at the next frame or read timeout); civetweb then closes it.
    mg_close_connection(conn_);
  }

  std::shared_ptr<WebSocketSession> session;

 private:
  mg_connection* const conn_;
};

}  // namespace

WebSocketEndpoint::WebSocketEndpoint(Open open, size_t max_connections)
    : open_(std::move(open)), max_(max_connections) {}

void WebSocketEndpoint::Attach(mg_context* context, const char* path) {
  mg_set_websocket_handler(context, path, &OnConnect, &OnReady, &OnData, &OnClose, this);
}

int WebSocketEndpoint::OnConnect(const mg_connection*, void* self) {
  auto* endpoint = static_cast<WebSocketEndpoint*>(self);
  // Counted from OnReady to OnClose (both called exactly when a link exists), so that
  // a refused or failed handshake cannot unbalance the count. Upgrades racing here may
  // pass together: civetweb's thread pool is the hard bound.
  if (endpoint->live_.load() >= endpoint->max_) {
    spdlog::warn("websocket: refused an upgrade, {} connections open", endpoint->max_);
    return 1;  // civetweb refuses the upgrade
  }
  return 0;
}

void WebSocketEndpoint::OnReady(mg_connection* conn, void* self) {
  auto* endpoint = static_cast<WebSocketEndpoint*>(self);
  endpoint->live_.fetch_add(1);
  auto* link = new CivetLink(conn);  // deleted in OnClose
  mg_set_user_connection_data(conn, link);
  link->session = endpoint->open_(link);
  if (!link->session) link->Close();
}

int WebSocketEndpoint::OnData(mg_connection* conn, int bits, char* data, size_t size, void*) {
  auto* link = static_cast<CivetLink*>(mg_get_user_connection_data(conn));
  if (!link || !link->session) return 0;
  const int opcode = bits & 0x0f;
  const bool fin = (bits & 0x80) != 0;
  return link->session->OnFrame(opcode, fin, data, size) ? 1 : 0;
}

void WebSocketEndpoint::OnClose(const mg_connection* conn, void* self) {
  auto* endpoint = static_cast<WebSocketEndpoint*>(self);
  auto* link = static_cast<CivetLink*>(mg_get_user_connection_data(conn));
  if (!link) return;
  if (link->session) link->session->OnDisconnected();  // no link call after this
  delete link;
  endpoint->live_.fetch_sub(1);
}

}  // namespace cave
