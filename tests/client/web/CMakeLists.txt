# The browser viewer's tests, run by node's own test runner (node --test) from
# client/web/node_modules: the chunk decoder alone; the page's XXH3, meshopt decoder and
# weld check against chunks from a real cave-server; cave-server's /ws from a plain
# WebSocket client; the page end to end in headless Chromium
# (Debian's /usr/bin/chromium through puppeteer-core). Included from
# tests/CMakeLists.txt; absent when the viewer is not built (no Node.js).
if(NOT CAVE_WEB_BUILT)
  return()
endif()
set(CAVE_WEB_TEST_ENV
  CAVE_SERVER_BIN=$<TARGET_FILE:cave-server>
  CAVE_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto
  CAVE_WEB_ROOT=${CAVE_WEB_ROOT}
  CAVE_TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp)
function(cave_web_test name file labels timeout)
  add_test(NAME ${name} COMMAND ${CAVE_NODE} --test --test-reporter=spec
           ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${CAVE_WEB_TEST_ENV}" LABELS "${labels}"
                       TIMEOUT ${timeout})
endfunction()
cave_web_test(viewer_chunk_codec chunk_codec_test.mjs unit 60)
cave_web_test(viewer_chunk_hash chunk_hash_test.mjs integration 120)
cave_web_test(viewer_weld weld_test.mjs integration 120)
cave_web_test(viewer_chunk_meshopt chunk_meshopt_test.mjs integration 120)
cave_web_test(viewer_websocket websocket_endpoint_test.mjs integration 120)
cave_web_test(viewer_e2e viewer_e2e_test.mjs "integration;browser" 600)
# Chromium renders in software on both cores: run it alone.
set_tests_properties(viewer_e2e PROPERTIES RUN_SERIAL TRUE)
