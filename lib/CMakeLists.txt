# One target per area (DESIGN.md). Headers live in include/nncd/<area>/.
set(NNCD_INCLUDE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# nncd::core: the random generator, the input-error type, the component registry.
add_library(nncd_core STATIC src/core/registry.cpp)
target_include_directories(nncd_core PUBLIC ${NNCD_INCLUDE})
nncd_target_defaults(nncd_core)

# nncd::space: C-spaces, the compound space and the spec parser.
add_library(nncd_space STATIC src/space/atom.cpp src/space/compound.cpp src/space/spec.cpp)
target_include_directories(nncd_space PUBLIC ${NNCD_INCLUDE})
target_link_libraries(nncd_space PUBLIC nncd_core)
nncd_target_defaults(nncd_space)

# nncd::volume: unit-ball volumes, connection radii.
add_library(nncd_volume STATIC src/volume/ball_volume.cpp src/volume/quadrature.cpp src/volume/radius.cpp)
target_link_libraries(nncd_volume PUBLIC nncd_space)
nncd_target_defaults(nncd_volume)

# nncd::nn: NN backends, templates over the space in headers, and what of
# them needs no space type (the result sort, the scans' bounding kernels,
# random_grid's design) compiled once here.
add_library(nncd_nn STATIC src/nn/neighbor_sort.cpp src/nn/random_grid_design.cpp src/nn/scan_bounds.cpp)
target_link_libraries(nncd_nn PUBLIC nncd_space)
nncd_target_defaults(nncd_nn)

# nncd::nn_cgal: the CGAL kd-tree backend, apart so that nncd::nn needs no CGAL.
find_package(CGAL REQUIRED)
add_library(nncd_nn_cgal INTERFACE)
target_link_libraries(nncd_nn_cgal INTERFACE nncd_nn CGAL::CGAL)
nncd_target_defaults(nncd_nn_cgal)

# nncd::nn_factory: the backend registry, each backend's entry in a file of its
# own (src/nn/backends/), compiled once for every dispatched space. A new
# backend's file is found here without a change to this list.
file(GLOB NNCD_NN_BACKEND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/nn/backends/*.cpp)
add_library(nncd_nn_factory STATIC src/nn/factory.cpp ${NNCD_NN_BACKEND_SOURCES})
target_link_libraries(nncd_nn_factory PUBLIC nncd_nn_cgal)
nncd_target_defaults(nncd_nn_factory)

# nncd::collision: meshes, scenes, and the checkers (FCL, libccd, boxes, hypercube).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
# Every source of the area (a new checker is one more file, registered in
# checker_registry.cpp).
file(GLOB NNCD_COLLISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/collision/*.cpp)
add_library(nncd_collision STATIC ${NNCD_COLLISION_SOURCES})
target_link_libraries(nncd_collision PUBLIC nncd_space Eigen3::Eigen PRIVATE fcl ccd)
nncd_target_defaults(nncd_collision)

# nncd::local: the discrete local planner and the inflation it needs.
add_library(nncd_local STATIC src/local/inflation.cpp src/local/motion_sweep.cpp)
target_link_libraries(nncd_local PUBLIC nncd_collision nncd_space)
nncd_target_defaults(nncd_local)

# nncd::io: reading states, meshes and problems; writing results.
find_package(assimp REQUIRED)
add_library(nncd_io STATIC src/io/state_csv.cpp src/io/mesh_io.cpp src/io/omplapp_cfg.cpp src/io/ompl_benchmark_log.cpp)
target_link_libraries(nncd_io PUBLIC nncd_space nncd_nn nncd_collision PRIVATE assimp::assimp)
nncd_target_defaults(nncd_io)

# nncd::scenario: the procedural scenarios and OMPL.app problems, as Problems.
add_library(nncd_scenario STATIC
  src/scenario/problem.cpp src/scenario/scenario_spec.cpp src/scenario/omplapp_problem.cpp src/scenario/sectioned_copies.cpp
  src/scenario/hypercube.cpp src/scenario/grid3d.cpp src/scenario/random_polygons.cpp src/scenario/cubicles.cpp)
target_link_libraries(nncd_scenario PUBLIC nncd_collision nncd_io nncd_local)
nncd_target_defaults(nncd_scenario)

# nncd::planner: sPRM*, Lazy-sPRM*, ... (header-only templates over space, NN, CD, LP).
add_library(nncd_planner INTERFACE)
target_link_libraries(nncd_planner INTERFACE nncd_nn nncd_local nncd_volume nncd_collision)
nncd_target_defaults(nncd_planner)

# nncd::profile: the profiler, and the timed index, checker and local planner.
# The run record is written with nlohmann/json, the one JSON library.
find_package(nlohmann_json 3 REQUIRED)
add_library(nncd_profile STATIC src/profile/profiler.cpp src/profile/record.cpp)
target_link_libraries(nncd_profile PUBLIC nncd_nn nncd_local nncd_collision nlohmann_json::nlohmann_json)
nncd_target_defaults(nncd_profile)

# nncd::ompl: nncd's NN backends, profiler and collision checkers inside
# OMPL's planners (header-only; only when OMPL is found, as it is in CI).
nncd_find_ompl()
set(NNCD_OPTIONAL_LIBRARIES)
if(NNCD_HAVE_OMPL)
  add_library(nncd_ompl INTERFACE)
  target_link_libraries(nncd_ompl INTERFACE nncd_nn_factory nncd_profile nncd_scenario nncd_planner nncd_ompl_imported)
  nncd_target_defaults(nncd_ompl)
  list(APPEND NNCD_OPTIONAL_LIBRARIES nncd_ompl)
  # The installed nncdConfig.cmake wraps OMPL the same way (see it).
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/nncd_ompl.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nncd)
endif()
set(NNCD_HAVE_OMPL ${NNCD_HAVE_OMPL} PARENT_SCOPE)  # for nncdConfig.cmake.in

set(NNCD_LIBRARIES nncd_core nncd_space nncd_volume nncd_nn nncd_nn_cgal nncd_nn_factory
    nncd_collision nncd_local nncd_io nncd_scenario nncd_planner nncd_profile ${NNCD_OPTIONAL_LIBRARIES})
foreach(lib ${NNCD_LIBRARIES})
  string(REPLACE "nncd_" "" area ${lib})
  add_library(nncd::${area} ALIAS ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${area} POSITION_INDEPENDENT_CODE ON)
endforeach()

install(TARGETS ${NNCD_LIBRARIES} EXPORT nncdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/nncd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The layers as linked: one line "<area>: <areas it links>" per target, what
# tests/test_layers.py holds every #include of lib/ against (docs/DESIGN.md,
# "Areas and layers"). A target's link list is the one written-down source of
# what its area may use.
set(NNCD_LAYERS_TEXT "")
foreach(lib ${NNCD_LIBRARIES})
  get_target_property(type ${lib} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(deps ${lib} INTERFACE_LINK_LIBRARIES)
  else()
    get_target_property(deps ${lib} LINK_LIBRARIES)
  endif()
  set(areas "")
  foreach(dep IN LISTS deps)
    if(dep MATCHES "^nncd_([a-z_]+)$" AND NOT dep STREQUAL "nncd_ompl_imported")
      list(APPEND areas ${CMAKE_MATCH_1})
    endif()
  endforeach()
  string(REPLACE "nncd_" "" area ${lib})
  list(JOIN areas " " areas)
  string(APPEND NNCD_LAYERS_TEXT "${area}: ${areas}\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/nncd_layers.txt "${NNCD_LAYERS_TEXT}")
