# Google Benchmark programs; built into build/<preset>/bin (see README, Benchmarks).
file(GLOB CAVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${CAVE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cave_common benchmark::benchmark benchmark::benchmark_main)
endforeach()
# The start-up benchmark loads the embedded default world through the protobuf layer.
target_link_libraries(world_bench PRIVATE cave_proto)
# The chunk phases run on the default world and on a spec file (cave_proto loads both).
target_link_libraries(chunk_phase_bench PRIVATE cave_proto)
target_compile_definitions(chunk_phase_bench PRIVATE CAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The server's instrumentation lives in the server library.
target_link_libraries(metrics_bench PRIVATE cave_server_lib)
