include(GoogleTest)

# The layer checker (cmake/layer_check.cmake): it passes on this tree, and fails on a
# fixture tree with forbidden includes, naming each of them.
add_test(NAME layers.tree COMMAND ${CMAKE_COMMAND} -DCAVE_LAYERS_ROOT=${PROJECT_SOURCE_DIR}
  -P ${PROJECT_SOURCE_DIR}/cmake/layer_check.cmake)
add_test(NAME layers.fixture COMMAND ${CMAKE_COMMAND}
  -DCHECKER=${PROJECT_SOURCE_DIR}/cmake/layer_check.cmake
  -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/cmake/layer_fixture
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/layer_check_test.cmake)
set_tests_properties(layers.tree layers.fixture PROPERTIES LABELS unit)

# The embedded default world for the tests of common/ (default_world_spec.h): only this
# loader links the protobuf layer, so the tests themselves cannot include it.
add_library(cave_test_default_world STATIC common/world/default_world_spec.cpp)
target_link_libraries(cave_test_default_world PUBLIC cave_common PRIVATE cave_proto)

# Unit tests of the generation core, mirroring common/.
file(GLOB_RECURSE CAVE_COMMON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*_test.cpp)
add_executable(cave_common_tests ${CAVE_COMMON_TESTS})
target_link_libraries(cave_common_tests PRIVATE cave_common cave_test_default_world GTest::gtest
  GTest::gtest_main)
target_compile_definitions(cave_common_tests PRIVATE
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  CAVE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(cave_common_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
# The same suite once more with the SIMD noise kernel forced onto Highway's scalar
# target (common/noise/noise_batch.h): every batch-vs-scalar comparison then runs there.
add_test(NAME NoiseBatchScalarTarget COMMAND cave_common_tests)
set_tests_properties(NoiseBatchScalarTarget PROPERTIES ENVIRONMENT CAVE_NOISE_SCALAR=1 LABELS unit)

# Unit tests of the protobuf layer (conversion and loading of world specs).
file(GLOB_RECURSE CAVE_PROTO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/*_test.cpp)
add_executable(cave_proto_tests ${CAVE_PROTO_TESTS})
target_link_libraries(cave_proto_tests PRIVATE cave_proto GTest::gtest GTest::gtest_main)
target_compile_definitions(cave_proto_tests PRIVATE
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  CAVE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(cave_proto_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Unit tests of the server's parts (handler, cache, scheduler, config), no sockets.
file(GLOB_RECURSE CAVE_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*_test.cpp)
add_executable(cave_server_tests ${CAVE_SERVER_TESTS})
target_link_libraries(cave_server_tests PRIVATE cave_server_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(cave_server_tests PRIVATE
  CAVE_VERSION="${PROJECT_VERSION}"
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(cave_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Unit tests of the client's pictures (client/render), no processes.
file(GLOB_RECURSE CAVE_RENDER_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/client/render/*_test.cpp)
add_executable(cave_render_tests ${CAVE_RENDER_TESTS})
target_link_libraries(cave_render_tests PRIVATE cave_render GTest::gtest GTest::gtest_main)
target_compile_definitions(cave_render_tests PRIVATE
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(cave_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Integration tests run the real programs (cave-client, cave-server) as processes.
file(GLOB_RECURSE CAVE_CLIENT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/client/*_test.cpp)
list(FILTER CAVE_CLIENT_TESTS EXCLUDE REGEX "/client/render/")
if(CAVE_CLIENT_TESTS)
  add_executable(cave_client_tests ${CAVE_CLIENT_TESTS})
  # cave_client_lib: the raw-protocol test clients use client/net/stream_client.h
  # (and through it cave_proto and cave_common).
  target_link_libraries(cave_client_tests PRIVATE cave_client_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(cave_client_tests PRIVATE
    CAVE_CLIENT_BIN="$<TARGET_FILE:cave-client>"
    CAVE_SERVER_BIN="$<TARGET_FILE:cave-server>"
    CAVE_DOCKER_DIR="${PROJECT_SOURCE_DIR}/docker"
    CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    CAVE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  add_dependencies(cave_client_tests cave-client cave-server)
  gtest_discover_tests(cave_client_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# The browser viewer's node tests and its end-to-end test in headless Chromium.
add_subdirectory(client/web)

# The cluster on loopback: replicas behind HAProxy (scripts/cluster-local.sh).
add_subdirectory(cluster)

# Connection lifecycle against the real cave-server, from raw protobuf clients that share
# no code with client/ or the server's framing (tests/lifecycle/raw_connection.h).
add_executable(cave_lifecycle_tests lifecycle/raw_connection.cpp lifecycle/process_probe.cpp
  lifecycle/lifecycle_fixture.cpp lifecycle/cancel_close_test.cpp lifecycle/chaos_test.cpp
  lifecycle/websocket_test.cpp lifecycle/lod_request_test.cpp)
target_link_libraries(cave_lifecycle_tests PRIVATE cave_proto GTest::gtest GTest::gtest_main)
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(cave_lifecycle_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cave_lifecycle_tests PRIVATE
  CAVE_CLIENT_BIN="$<TARGET_FILE:cave-client>"
  CAVE_SERVER_BIN="$<TARGET_FILE:cave-server>"
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(cave_lifecycle_tests cave-server cave-client)
gtest_discover_tests(cave_lifecycle_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)

# docker/'s manifests, compose file, Prometheus and Grafana configuration: checks of
# configuration text against the release binaries, which a sanitizer build adds
# nothing to (and its yaml/json-heavy test costs a minute to compile under ASan).
if(NOT CAVE_SANITIZE)
  add_subdirectory(docker)
endif()
