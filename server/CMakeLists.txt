# The chunk server: everything but main() is a library, so that the unit tests and the
# fuzz target link the same code.
find_package(nlohmann_json CONFIG REQUIRED)
# Debian's libcivetweb-dev: the HTTP listener (http_listener.h says why civetweb). Its
# CMake package also imports the civetweb program (another Debian package), so the
# library is found directly.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(cave_server_lib STATIC chunk_cache.cpp histogram.cpp http_listener.cpp metrics.cpp
  prometheus_writer.cpp request_handler.cpp scheduler.cpp server.cpp server_config.cpp
  server_stats.cpp session.cpp session_registry.cpp structured_log.cpp websocket_codec.cpp
  websocket_endpoint.cpp)
target_include_directories(cave_server_lib PUBLIC ${ASIO_INCLUDE_DIR})
target_compile_definitions(cave_server_lib PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(cave_server_lib
  PUBLIC cave_common cave_proto spdlog::spdlog Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE ${CIVETWEB_LIBRARY})
target_include_directories(cave_server_lib PRIVATE ${CIVETWEB_INCLUDE_DIR})
add_dependencies(cave_server_lib cave_layers)
# cave_build_info{version} in /metrics.
target_compile_definitions(cave_server_lib PRIVATE CAVE_VERSION="${PROJECT_VERSION}")

add_executable(cave-server main.cpp)
target_link_libraries(cave-server PRIVATE cave_server_lib)
target_compile_definitions(cave-server PRIVATE CAVE_VERSION="${PROJECT_VERSION}"
  CAVE_DEFAULT_WEB_ROOT="${CAVE_WEB_ROOT}")
