# The chunk server: everything but main() is a library, so that the unit tests and the
# fuzz target link the same code.
find_package(nlohmann_json CONFIG REQUIRED)
add_library(cave_server_lib STATIC chunk_cache.cpp request_handler.cpp scheduler.cpp
  server.cpp server_config.cpp server_stats.cpp session.cpp session_registry.cpp
  websocket_session.cpp)
target_include_directories(cave_server_lib PUBLIC ${ASIO_INCLUDE_DIR})
target_compile_definitions(cave_server_lib PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(cave_server_lib
  PUBLIC cave_common cave_proto spdlog::spdlog Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cave_server_lib cave_layers)

add_executable(cave-server main.cpp)
target_link_libraries(cave-server PRIVATE cave_server_lib)
target_compile_definitions(cave-server PRIVATE CAVE_VERSION="${PROJECT_VERSION}")
