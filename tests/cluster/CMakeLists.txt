# The cluster on loopback (scripts/cluster-local.sh: cave-server replicas behind
# haproxy, configured from docker/haproxy.cfg), driven by the real programs. Included
# from tests/CMakeLists.txt with add_subdirectory(cluster). The tests skip themselves
# when haproxy is not installed.
find_package(nlohmann_json CONFIG REQUIRED)
add_executable(cave_cluster_tests cluster_test.cpp)
# The process helpers come from tests/client/server_process.h (header only).
target_link_libraries(cave_cluster_tests PRIVATE cave_common cave_proto
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(cave_cluster_tests PRIVATE
  CAVE_CLIENT_BIN="$<TARGET_FILE:cave-client>"
  CAVE_SERVER_BIN="$<TARGET_FILE:cave-server>"
  CAVE_CLUSTER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/cluster-local.sh"
  CAVE_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(cave_cluster_tests cave-client cave-server)
# Each test starts its own cluster (a few seconds); 120 s bounds a stuck one.
gtest_discover_tests(cave_cluster_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration TIMEOUT 120)
