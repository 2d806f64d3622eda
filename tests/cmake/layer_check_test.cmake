# The layer checker must fail, naming each violation and nothing else, on a fixture
# tree with forbidden includes (tests/cmake/layer_fixture), and must refuse a table with
# a cycle. (That it passes on the real tree is the test layers.tree.)
#   cmake -DCHECKER=cmake/layer_check.cmake -DFIXTURE=tests/cmake/layer_fixture
#         -P tests/cmake/layer_check_test.cmake

# Runs the checker on the fixture (with the table `table`, or the project's if "");
# sets ${rc} to its exit code and ${text} to what it printed.
function(run_checker table rc text)
  set(args -DCAVE_LAYERS_ROOT=${FIXTURE})
  if(NOT table STREQUAL "")
    list(APPEND args -DCAVE_LAYERS_TABLE=${table})
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} ${args} -P ${CHECKER} RESULT_VARIABLE result
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${rc} ${result} PARENT_SCOPE)
  set(${text} "${out}${err}" PARENT_SCOPE)
endfunction()

set(failures "")

run_checker("" rc text)
if(rc EQUAL 0)
  list(APPEND failures "the checker passed a tree with forbidden includes")
endif()
# One entry per forbidden line of the fixture: "FILE: UNIT may not include \"HEADER\"".
set(expected
    "common/noise/reaches_up.cpp: common/noise may not include \"common/world/world.h\""
    "common/mesh/sees_socket.h: common/mesh may not include \"asio.hpp\""
    "common/octree/sees_protobuf.cpp: common/octree may not include \"cave/world.pb.h\""
    "common/unlisted/orphan.cpp: in no unit"
    "server/draws.cpp: server may not include \"png.h\""
    "server/draws.cpp: server may not include \"client/cli_args.h\""
    "server/request_handler.cpp: server/request_handler may not include \"asio/ip/tcp.hpp\""
    "proto/convert.cpp: proto may not include \"server/session.h\""
    "client/command.cpp: client may not include \"asio.hpp\"")
foreach(line IN LISTS expected)
  string(FIND "${text}" "${line}" at)
  if(at EQUAL -1)
    list(APPEND failures "not reported: ${line}")
  endif()
endforeach()
list(LENGTH expected count)
string(FIND "${text}" "${count} violation(s)" at)
if(at EQUAL -1)
  list(APPEND failures "expected exactly ${count} violations (no false positives)")
endif()

run_checker(${FIXTURE}/cyclic_layers.cmake rc cyclic_text)
string(FIND "${cyclic_text}" "the table has a cycle among: common/world, common/chunk" at)
if(rc EQUAL 0 OR at EQUAL -1)
  list(APPEND failures "a cyclic table was not refused")
endif()

if(failures)
  string(REPLACE ";" "\n  " list "${failures}")
  message(FATAL_ERROR "layer checker test failed:\n  ${list}\nchecker output:\n${text}\n"
                      "with the cyclic table:\n${cyclic_text}")
endif()
message(STATUS "layer checker: all ${count} forbidden includes and the cycle reported")
