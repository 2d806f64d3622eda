# The generation core: plain data in, plain data out. One static library per folder,
# cave_<folder>, linked to the libraries of exactly the folders that cmake/layers.cmake
# lets it include; external libraries only where a folder uses them: GLM and the
# standard library throughout, xxHash, meshoptimizer and zstd (the wire encodings) only
# in chunk/, Highway (the SIMD kernels) only in noise/ and distribution/; never Asio, protobuf or
# libpng (pictures are drawn by the client, client/render). cave_common is every folder at
# once, for the layers above.

# cave_common_library(FOLDER SOURCES...): the library cave_FOLDER of common/FOLDER.
# A folder of headers only (no SOURCES) is an INTERFACE library.
function(cave_common_library folder)
  if(ARGN)
    add_library(cave_${folder} STATIC ${ARGN})
    add_dependencies(cave_${folder} cave_layers)  # no compiling past a layer violation
    set(scope PUBLIC)
  else()
    add_library(cave_${folder} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_link_libraries(cave_${folder} ${scope} glm::glm)
  foreach(dep IN LISTS CAVE_LAYER_common/${folder})
    if(dep MATCHES "^common/(.+)$")
      target_link_libraries(cave_${folder} ${scope} cave_${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY CAVE_COMMON_LIBRARIES cave_${folder})
endfunction()

# cave_use_highway(FOLDER): cave_FOLDER holds Highway kernels (dynamic dispatch); with
# CAVE_NOISE_STATIC_ONLY (the fuzz build) they are compiled for the static target only.
function(cave_use_highway folder)
  target_link_libraries(cave_${folder} PRIVATE hwy::hwy)
  if(CAVE_NOISE_STATIC_ONLY)
    target_compile_definitions(cave_${folder} PRIVATE HWY_COMPILE_ONLY_STATIC=1)
  endif()
endfunction()

# Bottom to top, as in cmake/layers.cmake. One source a line.

# Expected/Status, the convention for recoverable failures (base/expected.h): headers only.
cave_common_library(base)

cave_common_library(noise
  noise/fractal_noise.cpp
  noise/lattice_hash.cpp
  noise/noise_batch.cpp
  noise/noise_kind.cpp
  noise/perlin_noise.cpp
  noise/prng.cpp
  noise/simplex_noise.cpp)

# The SIMD noise kernel (noise_batch.cpp).
cave_use_highway(noise)

cave_common_library(mesh
  mesh/mesh_validation.cpp
  mesh/mesh_writer.cpp)

cave_common_library(octree
  octree/flood_fill.cpp
  octree/octree.cpp
  octree/octree_builder.cpp
  octree/voxel_grid.cpp)

cave_common_library(distribution
  distribution/bias.cpp
  distribution/bias_batch.cpp
  distribution/shape.cpp
  distribution/shape_distance_batch.cpp)
# The bias test and the shape distances over arrays (bias_batch.cpp, shape_distance_batch.cpp).
cave_use_highway(distribution)

cave_common_library(speleothem
  speleothem/speleothem_field.cpp
  speleothem/speleothem_params.cpp
  speleothem/stalactite_profile.cpp)

cave_common_library(surface
  surface/boundary_face.cpp
  surface/boundary_mesh.cpp
  surface/corner_fans.cpp
  surface/crack_patch.cpp
  surface/laplacian_smoothing.cpp
  surface/lattice_mesh.cpp
  surface/vertex_normals.cpp)

cave_common_library(world
  world/brick_cache.cpp
  world/cave_layout.cpp
  world/primitive_index.cpp
  world/world.cpp
  world/world_field.cpp
  world/world_field_points.cpp
  world/world_spec.cpp)

cave_common_library(chunk
  chunk/chunk_codec.cpp
  chunk/chunk_encoding.cpp
  chunk/chunk_faces.cpp
  chunk/chunk_generator.cpp
  chunk/chunk_mesh.cpp
  chunk/chunk_pipeline.cpp
  chunk/chunk_weld.cpp
  chunk/coarse_band.cpp
  chunk/component_cleanup.cpp
  chunk/lod_cover.cpp
  chunk/surface_projection.cpp
  chunk/region.cpp)
target_include_directories(cave_chunk PRIVATE ${XXHASH_INCLUDE_DIR} ${ZSTD_INCLUDE_DIR})
target_link_libraries(cave_chunk PRIVATE ${XXHASH_LIBRARY} meshoptimizer::meshoptimizer
  ${ZSTD_LIBRARY})

cave_common_library(protocol
  protocol/messages.cpp
  protocol/region_chunks.cpp
  protocol/world_info.cpp)

cave_common_library(model
  model/cave_model.cpp
  model/distribution_function.cpp)

get_property(CAVE_COMMON_LIBRARIES GLOBAL PROPERTY CAVE_COMMON_LIBRARIES)
add_library(cave_common INTERFACE)
target_link_libraries(cave_common INTERFACE ${CAVE_COMMON_LIBRARIES})
