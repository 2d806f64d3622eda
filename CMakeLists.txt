cmake_minimum_required(VERSION 3.25)
project(cave_world VERSION 0.1.0 LANGUAGES CXX)

# Generation is bit-exact (DESIGN.md, Determinism): no contraction of a*b+c into FMA,
# no fast-math anywhere, and one standard for every target.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CAVE_WERROR "Treat warnings as errors" ON)
option(CAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAVE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CAVE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CAVE_BUILD_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)
# Compiles the noise kernel for the baseline SIMD target only. Highway's per-target
# copies at -O1 with sanitizers take clang about 3 minutes, which the fuzz targets
# (protocol and decoders) do not need; generation stays bit-identical on every target.
option(CAVE_NOISE_STATIC_ONLY "Compile the SIMD noise kernel for the static target only" OFF)

add_compile_options(-Wall -Wextra -Wshadow -ffp-contract=off -fno-fast-math)
if(CAVE_WERROR)
  add_compile_options(-Werror)
endif()
if(CAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(hwy CONFIG REQUIRED)  # Highway, the SIMD noise kernel
find_package(Protobuf REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)

# Sources include each other by their path from the top ("common/noise/prng.h").
include_directories(${PROJECT_SOURCE_DIR})

# The layer rules (cmake/layers.cmake) fail the configure step, and the build: target
# cave_layers re-runs the check whenever a source changes, and every library waits for it.
include(cmake/layer_check.cmake)
include(cmake/layers.cmake)
cave_check_layers(${PROJECT_SOURCE_DIR})
set(CAVE_LAYERS_INPUTS "")
foreach(top IN LISTS CAVE_LAYER_SCANNED_ROOTS)
  list(APPEND CAVE_LAYERS_INPUTS ${top}/*.h ${top}/*.hpp ${top}/*.cpp ${top}/*.cc)
endforeach()
file(GLOB_RECURSE CAVE_LAYERS_INPUTS CONFIGURE_DEPENDS ${CAVE_LAYERS_INPUTS})
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/cave_layers.stamp
  COMMAND ${CMAKE_COMMAND} -DCAVE_LAYERS_ROOT=${PROJECT_SOURCE_DIR}
    -DCAVE_LAYERS_STAMP=${CMAKE_BINARY_DIR}/cave_layers.stamp
    -P ${PROJECT_SOURCE_DIR}/cmake/layer_check.cmake
  DEPENDS ${CAVE_LAYERS_INPUTS} cmake/layers.cmake cmake/layer_check.cmake
  COMMENT "Checking the layer rules (cmake/layers.cmake)")
add_custom_target(cave_layers ALL DEPENDS ${CMAKE_BINARY_DIR}/cave_layers.stamp)

# Where client/web's bundle (the browser viewer) is built; cave-server serves it by
# default.
set(CAVE_WEB_ROOT ${CMAKE_BINARY_DIR}/web)

add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(client/web)

if(CAVE_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAVE_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(tests/bench)
endif()
if(CAVE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
