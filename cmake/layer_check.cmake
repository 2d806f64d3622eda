# The layer table's vocabulary (the table itself is cmake/layers.cmake).

# Declares UNIT and what it may include (see cmake/layers.cmake).
macro(cave_layer unit)
  list(APPEND CAVE_LAYER_UNITS ${unit})
  set(CAVE_LAYER_${unit} ${ARGN})
endmacro()
