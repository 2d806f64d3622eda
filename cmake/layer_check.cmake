# The layer checker: scans the #include lines of every C++ source under common/,
# proto/, server/ and client/ of a tree against the table of cmake/layers.cmake and
# fails on any include the table does not allow, on a source outside every unit, and
# on a cycle in the table.
#
# In a project: include(cmake/layer_check.cmake), include(cmake/layers.cmake), then
# cave_check_layers(ROOT) stops the configure step with the list of violations.
# As a script (the build-time check and its tests):
#   cmake -DCAVE_LAYERS_ROOT=DIR [-DCAVE_LAYERS_TABLE=FILE] [-DCAVE_LAYERS_STAMP=FILE]
#         -P cmake/layer_check.cmake
# exits non-zero with the violations on stderr, or touches the stamp file on success.
# The table defaults to the cmake/layers.cmake beside this file.
#
# What it does not see: an include spelled through a macro, and what an allowed header
# includes in turn (each file is checked on its own lines). So the rules are transitive:
# server/request_handler may not include Asio, but it may include server/ headers, and
# it is their own rule (server may include Asio) that decides whether they do.

if(CMAKE_SCRIPT_MODE_FILE)
  cmake_minimum_required(VERSION 3.25)  # policies as in the project (IN_LIST)
endif()

set(CAVE_LAYER_EXTERNALS asio protobuf png)
set(CAVE_LAYER_PATTERN_asio "^asio(\\.hpp$|/)")
set(CAVE_LAYER_PATTERN_protobuf "(\\.pb\\.h$|^google/protobuf/)")
set(CAVE_LAYER_PATTERN_png "^png\\.h$")
# Quoted includes starting with one of these name a file of the tree.
set(CAVE_LAYER_TREE_ROOTS common proto server client tests)
set(CAVE_LAYER_SCANNED_ROOTS common proto server client)

# Declares UNIT and what it may include (see cmake/layers.cmake).
macro(cave_layer unit)
  list(APPEND CAVE_LAYER_UNITS ${unit})
  set(CAVE_LAYER_${unit} ${ARGN})
endmacro()

# True in ${out} if `path` is `unit` or lies under it (unit/... or unit.ext).
function(_cave_layer_under path unit out)
  set(result FALSE)
  string(LENGTH "${path}" path_length)
  string(LENGTH "${unit}" unit_length)
  if(NOT path_length LESS unit_length)
    string(SUBSTRING "${path}" 0 ${unit_length} head)
    string(SUBSTRING "${path}" ${unit_length} 1 next)
    if(head STREQUAL unit AND (next STREQUAL "" OR next STREQUAL "/" OR next STREQUAL "."))
      set(result TRUE)
    endif()
  endif()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# The longest declared unit holding `path` (relative to the root), or "" if none.
function(_cave_layer_unit_of path out)
  set(best "")
  set(best_length 0)
  foreach(unit IN LISTS CAVE_LAYER_UNITS)
    _cave_layer_under("${path}" "${unit}" under)
    string(LENGTH "${unit}" length)
    if(under AND length GREATER best_length)
      set(best "${unit}")
      set(best_length ${length})
    endif()
  endforeach()
  set(${out} "${best}" PARENT_SCOPE)
endfunction()

# True in ${out} if `unit` may include `target` (a unit or an external name).
function(_cave_layer_allows unit target out)
  _cave_layer_under("${target}" "${unit}" result)
  if(NOT result)
    foreach(entry IN LISTS CAVE_LAYER_${unit})
      _cave_layer_under("${target}" "${entry}" under)
      if(under)
        set(result TRUE)
        break()
      endif()
    endforeach()
  endif()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# Appends to ${out} a message for every cycle-forming edge: Kahn's algorithm over the
# declared units, an edge a -> b for every unit b that a's entries allow, except
# between a unit and the units nested in it (one library).
function(_cave_layer_cycles out)
  set(errors ${${out}})
  set(remaining ${CAVE_LAYER_UNITS})
  set(progress TRUE)
  while(remaining AND progress)
    set(progress FALSE)
    foreach(unit IN LISTS remaining)
      set(blocked FALSE)
      foreach(other IN LISTS remaining)
        _cave_layer_under("${other}" "${unit}" inner)
        _cave_layer_under("${unit}" "${other}" outer)
        if(inner OR outer)
          continue()
        endif()
        _cave_layer_allows("${unit}" "${other}" allowed)
        if(allowed)
          set(blocked TRUE)
          break()
        endif()
      endforeach()
      if(NOT blocked)
        list(REMOVE_ITEM remaining ${unit})
        set(progress TRUE)
      endif()
    endforeach()
  endwhile()
  if(remaining)
    string(REPLACE ";" ", " names "${remaining}")
    list(APPEND errors "the table has a cycle among: ${names}")
  endif()
  set(${out} ${errors} PARENT_SCOPE)
endfunction()

# Checks every source of the tree at `root`; returns the violations in ${out} (empty
# if none), one message each.
function(cave_layer_violations root out)
  set(errors "")
  _cave_layer_cycles(errors)
  set(globs "")
  foreach(top IN LISTS CAVE_LAYER_SCANNED_ROOTS)
    list(APPEND globs ${root}/${top}/*.h ${root}/${top}/*.hpp ${root}/${top}/*.cpp
         ${root}/${top}/*.cc)
  endforeach()
  file(GLOB_RECURSE sources RELATIVE ${root} ${globs})
  list(SORT sources)
  foreach(source IN LISTS sources)
    _cave_layer_unit_of("${source}" unit)
    if(unit STREQUAL "")
      list(APPEND errors "${source}: in no unit of cmake/layers.cmake (add its folder)")
      continue()
    endif()
    file(STRINGS ${root}/${source} lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]*)[>\"].*" "\\1" header
                           "${line}")
      string(REGEX MATCH "^[ \t]*#[ \t]*include[ \t]*\"" quoted "${line}")
      set(target "")
      foreach(external IN LISTS CAVE_LAYER_EXTERNALS)
        if(header MATCHES "${CAVE_LAYER_PATTERN_${external}}")
          set(target ${external})
          break()
        endif()
      endforeach()
      if(target STREQUAL "" AND quoted)
        string(REGEX REPLACE "/.*" "" first "${header}")
        if(first IN_LIST CAVE_LAYER_TREE_ROOTS)
          _cave_layer_unit_of("${header}" target)
          if(target STREQUAL "")
            set(target "${first}")  # a file in no unit: only its own tree may see it
          endif()
        endif()
      endif()
      if(target STREQUAL "")
        continue()
      endif()
      _cave_layer_allows("${unit}" "${target}" allowed)
      if(NOT allowed)
        string(REPLACE ";" " " may "${CAVE_LAYER_${unit}}")
        if(may STREQUAL "")
          set(may "nothing but itself")
        endif()
        list(APPEND errors
             "${source}: ${unit} may not include \"${header}\" (${target}), only: ${may}")
      endif()
    endforeach()
  endforeach()
  set(${out} ${errors} PARENT_SCOPE)
endfunction()

# Stops with the violations of the tree at `root`, if any.
function(cave_check_layers root)
  cave_layer_violations(${root} errors)
  if(errors)
    list(LENGTH errors count)
    string(REPLACE ";" "\n  " text "${errors}")
    message(FATAL_ERROR
            "layer check (cmake/layers.cmake): ${count} violation(s) in ${root}:\n  ${text}\n")
  endif()
endfunction()

if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  if(NOT DEFINED CAVE_LAYERS_ROOT)
    message(FATAL_ERROR "usage: cmake -DCAVE_LAYERS_ROOT=DIR [-DCAVE_LAYERS_TABLE=FILE] "
                        "[-DCAVE_LAYERS_STAMP=FILE] -P layer_check.cmake")
  endif()
  if(NOT DEFINED CAVE_LAYERS_TABLE)
    set(CAVE_LAYERS_TABLE ${CMAKE_CURRENT_LIST_DIR}/layers.cmake)
  endif()
  include(${CAVE_LAYERS_TABLE})
  cave_check_layers(${CAVE_LAYERS_ROOT})
  if(DEFINED CAVE_LAYERS_STAMP)
    file(TOUCH ${CAVE_LAYERS_STAMP})
  endif()
endif()
