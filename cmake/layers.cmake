# The layers of DESIGN.md as one table: every unit of the tree and the units it may
# include. It is the only place the layer rules are written down:
#   - cmake/layer_check.cmake scans every source under common/, proto/, server/ and
#     client/ against it, at configure time and again at build time (target
#     cave_layers, which every library waits for), and fails on a forbidden include;
#   - common/CMakeLists.txt links each folder's library to the libraries of exactly the
#     common/ folders listed here, so the link graph is this table.
#
# cave_layer(UNIT [MAY_INCLUDE...]):
#   UNIT is a folder (common/noise) or one file pair's stem (server/request_handler:
#   server/request_handler.h and .cpp); a source belongs to the longest unit that
#   holds it. A unit may include itself and the units under it; a listed entry allows
#   the unit of that name and every unit under it (common allows every common/ folder).
#   Three entries name external headers rather than folders: asio (<asio.hpp>,
#   <asio/...>), protobuf (any *.pb.h, <google/protobuf/...>) and png (<png.h>); other
#   system headers (GLM, xxHash, spdlog, the standard library) are not policed.
# The graph must be acyclic (checked). A new folder under common/ must be added here
# before its first source builds.

# The generation core, bottom to top. Derived from the real includes; each folder lists
# only what it uses. common/base (Expected/Status) is the vocabulary of failure, below all.
cave_layer(common/base)
cave_layer(common/noise)
cave_layer(common/mesh common/base)
cave_layer(common/octree)
cave_layer(common/distribution)
cave_layer(common/speleothem common/base common/distribution common/noise)
cave_layer(common/surface common/mesh common/octree)
cave_layer(common/world common/base common/distribution common/noise common/octree common/speleothem)
cave_layer(common/chunk common/base common/mesh common/octree common/surface common/world)
cave_layer(common/protocol common/chunk common/world)
cave_layer(common/model common/base common/distribution common/mesh common/noise common/octree
  common/speleothem common/surface)

# Protobuf and its conversion to and from common/ types: the only place that sees *.pb.h.
cave_layer(proto common protobuf)

# The server: sockets through Asio, but the request handler never sees one.
cave_layer(server common proto asio)
cave_layer(server/request_handler common proto server)

# The client: Asio only in its stream client (client/net); libpng only in its pictures
# (client/render, which knows meshes and nothing of the network).
cave_layer(client common proto client)
cave_layer(client/net common/base common/protocol proto asio)
cave_layer(client/render common/base common/mesh common/noise png)
