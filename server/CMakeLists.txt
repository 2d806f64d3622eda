add_executable(cave-server main.cpp)
target_include_directories(cave-server PRIVATE ${ASIO_INCLUDE_DIR})
target_compile_definitions(cave-server PRIVATE ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(cave-server PRIVATE cave_common spdlog::spdlog Threads::Threads)
