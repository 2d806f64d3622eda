# Google Benchmark programs; built into build/<preset>/bin (see README, Benchmarks).
file(GLOB CAVE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${CAVE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE cave_common benchmark::benchmark benchmark::benchmark_main)
endforeach()
# The start-up benchmark loads the embedded default world through the protobuf layer.
target_link_libraries(world_bench PRIVATE cave_proto)
