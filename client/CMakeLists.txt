find_package(nlohmann_json CONFIG REQUIRED)

# Pictures: the software mesh renderer (mesh_renderer.h, one file per stage), the PNG
# writer and the bitmap font. Only the client draws, so only the client links libpng.
add_library(cave_render STATIC
  render/ambient_occlusion.cpp
  render/bitmap_font.cpp
  render/cutaway_block.cpp
  render/mesh_renderer.cpp
  render/png_writer.cpp
  render/rasteriser.cpp
  render/scene.cpp
  render/shading.cpp
  render/shadow_map.cpp)
target_link_libraries(cave_render PUBLIC cave_base cave_mesh cave_noise glm::glm PRIVATE PNG::PNG)
add_dependencies(cave_render cave_layers)

# The commands and the stream client. One source a line.
add_library(cave_client_lib STATIC
  chunk_check.cpp
  cli_args.cpp
  fetch_command.cpp
  fetch_stream.cpp
  generate_command.cpp
  health_command.cpp
  info_command.cpp
  latency_plot.cpp
  load_client.cpp
  load_command.cpp
  load_requests.cpp
  model_command.cpp
  move_pattern.cpp
  net/handshake.cpp
  net/stream_client.cpp
  region_arg.cpp
  region_generation.cpp
  region_output.cpp
  region_receiver.cpp
  replay_command.cpp
  replay_manifest.cpp
  view_region.cpp)
target_link_libraries(cave_client_lib PUBLIC cave_common cave_proto cave_render spdlog::spdlog
  nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(cave_client_lib cave_layers)
# Asio is used only inside net/*.cpp (its headers stay out of the library's interface).
target_include_directories(cave_client_lib PRIVATE ${ASIO_INCLUDE_DIR})
target_compile_definitions(cave_client_lib PRIVATE ASIO_STANDALONE ASIO_NO_DEPRECATED)
add_executable(cave-client main.cpp)
target_link_libraries(cave-client PRIVATE cave_client_lib)
target_compile_definitions(cave-client PRIVATE CAVE_VERSION="${PROJECT_VERSION}")
