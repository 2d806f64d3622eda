# Wire protocol and world spec messages (protobuf). The `.proto` files arrive with the
# chunked-world and streaming issues; this directory already builds an empty library so
# that targets can depend on it.
add_library(cave_proto INTERFACE)
target_link_libraries(cave_proto INTERFACE protobuf::libprotobuf cave_common)
