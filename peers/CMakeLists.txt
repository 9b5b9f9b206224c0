# nncd_peers: the implementations nncd is measured and checked against, each
# behind nncd's own interface (NearestNeighbors, Checker; docs/DESIGN.md,
# "Testing and measurement rules"): bench's peers (OMPL's GNAT and planners,
# nanoflann, FCL as OMPL.app calls it) and the tests' and fuzzers' oracle
# (the same FCL peer). Header-only, not installed; a user of one links what
# it wraps (OMPL for the OMPL peers).
find_package(fcl 0.7 REQUIRED)
add_library(nncd_peers INTERFACE)
target_include_directories(nncd_peers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nncd_peers INTERFACE nncd::collision nncd::scenario fcl)
