# The deployment files of docker/ read as data: the probes, health checks and scrape
# settings must point at the real server's HTTP routes (checked against the real
# cave-server). Included from tests/CMakeLists.txt with add_subdirectory(docker).
find_package(nlohmann_json CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
add_executable(cave_docker_tests manifests_test.cpp)
# The process and HTTP helpers come from tests/client (header only).
target_link_libraries(cave_docker_tests PRIVATE yaml-cpp nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main)
target_include_directories(cave_docker_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cave_docker_tests PRIVATE
  CAVE_SERVER_BIN="$<TARGET_FILE:cave-server>"
  CAVE_DOCKER_DIR="${PROJECT_SOURCE_DIR}/docker"
  CAVE_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(cave_docker_tests cave-server)
gtest_discover_tests(cave_docker_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS integration TIMEOUT 120)
