# The generation core: plain data in, plain data out. Depends on GLM, the standard
# library, libpng (pictures), xxHash (content hashes), meshoptimizer and zstd (the
# compressed chunk encoding); never on Asio or protobuf.
file(GLOB_RECURSE CAVE_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cave_common STATIC ${CAVE_COMMON_SOURCES})
target_include_directories(cave_common PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${XXHASH_INCLUDE_DIR} ${ZSTD_INCLUDE_DIR})
target_link_libraries(cave_common PUBLIC glm::glm Threads::Threads PRIVATE PNG::PNG ${XXHASH_LIBRARY}
  meshoptimizer::meshoptimizer ${ZSTD_LIBRARY})
target_compile_definitions(cave_common PUBLIC CAVE_VERSION="${PROJECT_VERSION}")
