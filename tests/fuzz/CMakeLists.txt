# libFuzzer targets (clang only): configure with the `fuzz` preset, which compiles
# everything with -fsanitize=fuzzer-no-link plus ASan and UBSan; run with
# scripts/run-fuzz.sh.
add_executable(request_fuzz request_fuzz.cpp)
# cave_client_lib: the client's RegionReceiver checks what the handler sends.
target_link_libraries(request_fuzz PRIVATE cave_server_lib cave_client_lib)
target_compile_options(request_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(request_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(chunk_decode_fuzz chunk_decode_fuzz.cpp)
target_link_libraries(chunk_decode_fuzz PRIVATE cave_common)
target_compile_options(chunk_decode_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(chunk_decode_fuzz PRIVATE -fsanitize=fuzzer)
