# Google Benchmark programs; built into build/<preset>/bin (see README, Benchmarks).
file(GLOB CAVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
# Programs with their own main (options of their own), and programs that need the
# protobuf layer (cave_proto, which brings cave_common); the rest link the core only.
set(CAVE_BENCH_OWN_MAIN chunk_codec_bench serve_bench)
set(CAVE_BENCH_PROTO chunk_frame_bench)
foreach(src ${CAVE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  if(name IN_LIST CAVE_BENCH_OWN_MAIN)
    target_link_libraries(${name} PRIVATE cave_proto benchmark::benchmark)
  elseif(name IN_LIST CAVE_BENCH_PROTO)
    target_link_libraries(${name} PRIVATE cave_proto benchmark::benchmark benchmark::benchmark_main)
  else()
    target_link_libraries(${name} PRIVATE cave_common benchmark::benchmark benchmark::benchmark_main)
  endif()
endforeach()
# The start-up benchmark loads the embedded default world through the protobuf layer.
target_link_libraries(world_bench PRIVATE cave_proto)
# The chunk phases run on the default world and on a spec file (cave_proto loads both).
target_link_libraries(chunk_phase_bench PRIVATE cave_proto)
target_compile_definitions(chunk_phase_bench PRIVATE CAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The server's instrumentation lives in the server library.
target_link_libraries(metrics_bench PRIVATE cave_server_lib)
