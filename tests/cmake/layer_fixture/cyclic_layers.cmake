# A table with a cycle (world -> chunk -> world): the checker must refuse it.
cave_layer(common/noise)
cave_layer(common/world common/noise common/chunk)
cave_layer(common/chunk common/world)
