# The browser viewer: esbuild bundles src/ (three.js, protobufjs with the descriptor of
# proto/cave/protocol.proto, hash-wasm) into ${CAVE_WEB_ROOT}: index.html and viewer.js,
# the folder cave-server serves by default. The npm packages come from
# package-lock.json through `npm ci`, which scripts/install-deps.sh runs; nothing is
# fetched at build or run time. Without Node.js the viewer is not built (a warning).
# CAVE_WEB_ROOT is set by the top-level CMakeLists.txt.
find_program(CAVE_NODE node)
if(NOT CAVE_NODE)
  message(WARNING "node not found: the browser viewer is not built (scripts/install-deps.sh installs it)")
  set(CAVE_WEB_BUILT OFF CACHE INTERNAL "")
  return()
endif()
set(CAVE_WEB_BUILT ON CACHE INTERNAL "")
set(CAVE_WEB_INPUTS build.mjs proto_descriptor.mjs package.json package-lock.json
  src/index.html src/main.js src/chunk_codec.js src/chunk_hash.js src/connection.js
  src/controls.js src/hud.js src/protocol.js src/protocol_types.js src/scene.js
  src/streamer.js src/weld.js src/chunk_meshopt.js)
list(TRANSFORM CAVE_WEB_INPUTS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_custom_command(
  OUTPUT ${CAVE_WEB_ROOT}/index.html ${CAVE_WEB_ROOT}/viewer.js
  COMMAND ${CAVE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --out ${CAVE_WEB_ROOT}
          --proto-dir ${PROJECT_SOURCE_DIR}/proto
  DEPENDS ${CAVE_WEB_INPUTS} ${PROJECT_SOURCE_DIR}/proto/cave/protocol.proto
          ${PROJECT_SOURCE_DIR}/proto/cave/world.proto
  COMMENT "Bundling the browser viewer into ${CAVE_WEB_ROOT}"
  VERBATIM)
add_custom_target(cave_web ALL DEPENDS ${CAVE_WEB_ROOT}/index.html ${CAVE_WEB_ROOT}/viewer.js)
add_dependencies(cave-server cave_web)
