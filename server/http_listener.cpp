#include "server/http_listener.h"

#include <cstring>
#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

#include <civetweb.h>
#include <spdlog/spdlog.h>

namespace cave {
namespace {

// Two threads for requests: Prometheus scrapes one connection at a time and probes are
// seconds apart, so two keep a slow scrape from delaying a probe without idle threads.
// With /ws two more for upgrades, which hold a thread only for the handshake (the
// connection then leaves civetweb: websocket_endpoint.h).
constexpr size_t kRequestThreads = 2;
constexpr size_t kUpgradeThreads = 2;
// A client that does not send its request within this time is dropped.
constexpr const char* kRequestTimeoutMs = "5000";

void Reply(mg_connection* conn, int status, const char* reason, const char* type,
           const std::string& body, bool head, const char* extra_headers = "") {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\n"
            "Cache-Control: no-store\r\n%sConnection: close\r\n\r\n",
            status, reason, type, body.size(), extra_headers);
  if (!head) mg_write(conn, body.data(), body.size());
}

int LogMessage(const mg_connection*, const char* message) {
  spdlog::warn("http: {}", message);
  return 1;  // handled: civetweb prints nothing itself
}

}  // namespace

HttpListener::HttpListener(Routes routes) : routes_(std::move(routes)) {
  mg_init_library(0);
}

HttpListener::~HttpListener() {
  Stop();
  mg_exit_library();
}

Status HttpListener::Start(const std::string& host, uint16_t port) {
  if (host.empty() || host.find_first_of(":,[] ") != std::string::npos) {
    return Unexpected("bad --http-host '" + host + "' (an IPv4 address)");
  }
  const std::string ports = host + ":" + std::to_string(port);
  const std::string threads =
      std::to_string(kRequestThreads + (routes_.open_websocket ? kUpgradeThreads : 0));
  std::vector<const char*> options = {"listening_ports",     ports.c_str(),
                                      "num_threads",         threads.c_str(),
                                      "request_timeout_ms",  kRequestTimeoutMs,
                                      "enable_keep_alive",   "no",
                                      "static_file_max_age", "0"};
  options.push_back(nullptr);
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof callbacks);
  callbacks.log_message = LogMessage;
  mg_init_data init{&callbacks, this, options.data()};
  char text[256] = "";
  unsigned code = 0;
  mg_error_data error_data{&code, text, sizeof text};
  context_ = mg_start2(&init, &error_data);
  if (!context_) {
    return Unexpected("cannot listen for HTTP on " + ports + ": " +
                      (text[0] ? text : "unknown error"));
  }
  mg_server_port bound[1];
  if (mg_get_server_ports(context_, 1, bound) < 1) {
    Stop();
    return Unexpected("cannot learn the HTTP port");
  }
  port_ = static_cast<uint16_t>(bound[0].port);
  mg_set_request_handler(context_, "/", &HttpListener::Handle, this);
  if (routes_.open_websocket) {
    websocket_ = std::make_unique<WebSocketEndpoint>(routes_.open_websocket);
    websocket_->Attach(context_, "/ws");
  }
  return OkStatus();
}

void HttpListener::Stop() {
  if (!context_) return;
  mg_stop(context_);
  context_ = nullptr;
}

int HttpListener::Handle(mg_connection* conn, void* self) {
  return static_cast<HttpListener*>(self)->Answer(conn);
}

int HttpListener::Answer(mg_connection* conn) {
  const mg_request_info* request = mg_get_request_info(conn);
  const std::string_view method = request->request_method ? request->request_method : "";
  const std::string_view path = request->local_uri ? request->local_uri : "";
  const bool head = method == "HEAD";
  const char* text = "text/plain; charset=utf-8";
  if (path != "/metrics" && path != "/healthz" && path != "/readyz") {
    if (routes_.web_root.empty() || (method != "GET" && !head)) {
      Reply(conn, 404, "Not Found", text, "not found\n", head);
      return 404;
    }
    return ServeFile(conn, path, head);
  }
  if (method != "GET" && !head) {
    Reply(conn, 405, "Method Not Allowed", text, "use GET\n", false, "Allow: GET, HEAD\r\n");
    return 405;
  }
  if (path == "/metrics") {
    Reply(conn, 200, "OK", "text/plain; version=0.0.4; charset=utf-8", routes_.metrics(), head);
    return 200;
  }
  const std::string why = path == "/healthz" ? routes_.not_alive() : routes_.not_ready();
  if (!why.empty()) {
    Reply(conn, 503, "Service Unavailable", text, why + "\n", head);
    return 503;
  }
  Reply(conn, 200, "OK", text, path == "/healthz" ? "ok\n" : "ready\n", head);
  return 200;
}

int HttpListener::ServeFile(mg_connection* conn, std::string_view path, bool head) {
  const char* text = "text/plain; charset=utf-8";
  // Names of the built viewer only: letters, digits, '.', '-', '_' and '/', no "..".
  const bool plain = path.size() < 256 && path.front() == '/' &&
                     path.find("..") == std::string_view::npos &&
                     path.find_first_not_of(
                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                         "0123456789._-/") == std::string_view::npos;
  std::error_code ec;
  const std::filesystem::path file =
      std::filesystem::path(routes_.web_root) / (path == "/" ? "index.html" : path.substr(1));
  if (!plain || !std::filesystem::is_regular_file(file, ec)) {
    Reply(conn, 404, "Not Found", text, "not found\n", head);
    return 404;
  }
  const std::string name = file.string();
  if (head) {
    const auto size = std::filesystem::file_size(file, ec);
    mg_printf(conn, "HTTP/1.1 200 OK\r\nContent-Length: %llu\r\nConnection: close\r\n\r\n",
              static_cast<unsigned long long>(ec ? 0 : size));
  } else {
    // civetweb sends the file with its Content-Type (by extension), Content-Length and
    // Last-Modified; static_file_max_age 0 so that a rebuilt viewer is picked up at once.
    mg_send_mime_file(conn, name.c_str(), nullptr);
  }
  return 200;
}

}  // namespace cave
