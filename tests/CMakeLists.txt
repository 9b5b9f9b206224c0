find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

# One test binary per area, discovered by ctest.
# nncd_test(name sources... [ENVIRONMENT VAR=value...]): a gtest binary, its
# tests discovered; ENVIRONMENT is set for each of them.
function(nncd_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "ENVIRONMENT")
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  nncd_target_defaults(${name})
  if(ARG_ENVIRONMENT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The tests that run OMPL's LazyPRMstar (test_cli, test_ompl): full allocation stacks, so that
# ci/lsan.supp can name OMPL 1.5.2's LazyPRM leak (ASAN_OPTIONS is read by
# asan builds only).
set(NNCD_FULL_STACKS "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0")

nncd_test(test_space test_space.cpp test_spec.cpp)
target_link_libraries(test_space PRIVATE nncd::space)

nncd_test(test_volume test_volume.cpp test_radius.cpp)
target_link_libraries(test_volume PRIVATE nncd::volume)

nncd_test(test_cli test_cli.cpp test_registry.cpp test_merge.cpp ENVIRONMENT ${NNCD_FULL_STACKS})
target_link_libraries(test_cli PRIVATE nncd_cli nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE NNCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The installed binary: exit codes as a user sees them.
add_test(NAME cli.radius_bad_spec_exits_2
         COMMAND sh -c "$<TARGET_FILE:nncd> radius --space 'SE3:1,x' --n 100; test $? -eq 2")
add_test(NAME cli.radius_prints_json COMMAND nncd radius --space SE3 --n 1000)
set_tests_properties(cli.radius_prints_json PROPERTIES PASS_REGULAR_EXPRESSION "\"r_n\":")
add_test(NAME cli.collide_bad_scenario_exits_2
         COMMAND sh -c "echo 0,0 > cli_pose.csv; $<TARGET_FILE:nncd> collide --scenario 'hypercube:d=2,size=3' --poses cli_pose.csv; test $? -eq 2")
add_test(NAME cli.collide_prints_answers
         COMMAND sh -c "printf '0.5,0.5\\n0.1,0.1\\n' > cli_poses.csv; $<TARGET_FILE:nncd> collide --scenario hypercube:d=2 --poses cli_poses.csv")
set_tests_properties(cli.collide_prints_answers PROPERTIES PASS_REGULAR_EXPRESSION "^0\n1\n$")

# bench runs the user's own OMPL.app problem files (NNCD_BENCH_PROBLEMS,
# benchmarks/bench_problems.hpp): a folder's .cfg files join the mesh
# families, and a path it cannot run fails a benchmark naming it.
if(TARGET bench)
  add_test(NAME bench.user_problems_join_the_mesh_families COMMAND $<TARGET_FILE:bench> --benchmark_list_tests)
  set_tests_properties(bench.user_problems_join_the_mesh_families PROPERTIES
    ENVIRONMENT "NNCD_BENCH_PROBLEMS=${CMAKE_CURRENT_SOURCE_DIR}/data/omplapp/3D"
    PASS_REGULAR_EXPRESSION "CD/cfg:cubicles/omplapp_fcl/m:1356\n.*CDSetup/cfg:cubicles/fcl.*Chi/ompl_RRTstar/cfg:cubicles/n:10000")
  add_test(NAME bench.user_problems_bad_path_is_named
           COMMAND $<TARGET_FILE:bench> --benchmark_filter=NNCD_BENCH_PROBLEMS)
  set_tests_properties(bench.user_problems_bad_path_is_named PROPERTIES
    ENVIRONMENT "NNCD_BENCH_PROBLEMS=/no/such/folder"
    PASS_REGULAR_EXPRESSION "CD/NNCD_BENCH_PROBLEMS/error:0 .*NNCD_BENCH_PROBLEMS: /no/such/folder is neither a .cfg file nor a folder")
endif()

# The generated benchmark problems of data/ are what their generator writes
# (tools/make_mesh_problems.py), byte for byte.
add_test(NAME data.mesh_problems_regenerate
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/make_mesh_problems.py --check)

# The README's component tables are what the registry says (nncd list --json).
add_test(NAME readme.components COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/readme_components.py
                                        --nncd $<TARGET_FILE:nncd> --check)

# The layers: every #include of lib/ within what its area's target links
# (lib/CMakeLists.txt writes the link lists to nncd_layers.txt).
add_test(NAME layers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/test_layers.py
                             --layers ${PROJECT_BINARY_DIR}/nncd_layers.txt --root ${PROJECT_SOURCE_DIR})

# The oracle harness, compiled once for every dispatched space and shared by
# the NN test binaries (each instantiating it cost more than its own tests).
add_library(nncd_test_nn_oracle STATIC nn_oracle.cpp)
target_link_libraries(nncd_test_nn_oracle PUBLIC GTest::gtest nncd::nn_factory nncd::volume)
target_include_directories(nncd_test_nn_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
nncd_target_defaults(nncd_test_nn_oracle)

# One binary per test_nn_*.cpp: a backend's own tests are one new file, and
# test_nn_every_backend.cpp runs every registered backend against the oracle.
file(GLOB nn_backend_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_nn_*.cpp)
foreach(source ${nn_backend_tests})
  get_filename_component(target ${source} NAME_WE)
  nncd_test(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE nncd_test_nn_oracle)
endforeach()

nncd_test(test_fcl_checker test_fcl_checker.cpp alloc_counter.cpp)
target_link_libraries(test_fcl_checker PRIVATE nncd::collision nncd::scenario nncd_peers)
target_compile_definitions(test_fcl_checker PRIVATE NNCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# White-box: the FCL checker's start-cut grid, a private part of the area.
nncd_test(test_cut_grid test_cut_grid.cpp)
target_link_libraries(test_cut_grid PRIVATE nncd::collision)
target_include_directories(test_cut_grid PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/collision)

nncd_test(test_local test_local.cpp)
target_link_libraries(test_local PRIVATE nncd::local)

nncd_test(test_motion_sweep test_motion_sweep.cpp)
target_link_libraries(test_motion_sweep PRIVATE nncd::local)

nncd_test(test_collision test_collision.cpp alloc_counter.cpp)
target_link_libraries(test_collision PRIVATE nncd::collision)

nncd_test(test_io test_io.cpp test_omplapp.cpp test_ompl_benchmark_log.cpp)
target_link_libraries(test_io PRIVATE nncd::io nncd::scenario nncd_peers)
target_compile_definitions(test_io PRIVATE NNCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                           NNCD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

nncd_test(test_scenario test_scenario.cpp)
target_link_libraries(test_scenario PRIVATE nncd::scenario)

nncd_test(test_planner_prm test_planner_prm.cpp test_planner_connection.cpp)
target_link_libraries(test_planner_prm PRIVATE nncd::planner nncd::scenario nncd::nn_factory)

nncd_test(test_planner_rrt test_planner_rrt.cpp)
target_link_libraries(test_planner_rrt PRIVATE nncd::planner nncd::scenario nncd::nn_factory)

nncd_test(test_planner_fmt test_planner_fmt.cpp)
target_link_libraries(test_planner_fmt PRIVATE nncd::planner nncd::scenario nncd::nn_factory)

nncd_test(test_planner_batch_neighbors test_planner_batch_neighbors.cpp)
target_link_libraries(test_planner_batch_neighbors PRIVATE nncd::planner nncd::scenario nncd::nn_factory nncd::profile)

nncd_test(test_profile test_profile.cpp)
target_link_libraries(test_profile PRIVATE nncd::profile nncd::nn_factory nncd::scenario)

if(TARGET nncd::ompl)
  nncd_test(test_ompl test_ompl.cpp test_ompl_radius_connection.cpp ENVIRONMENT ${NNCD_FULL_STACKS})
  target_link_libraries(test_ompl PRIVATE nncd::ompl)
  # nncd's checker in OMPL against FCL as OMPL.app calls it (the peer header).
  nncd_test(test_ompl_collision test_ompl_collision.cpp alloc_counter.cpp)
  target_link_libraries(test_ompl_collision PRIVATE nncd::ompl nncd_peers)
  target_compile_definitions(test_ompl_collision PRIVATE NNCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

# The study's Python tools (tools/study.py, tools/report.py) with the nncd
# binary: in the release build only (the tools are not what the sanitizers
# check, and the CLI under them is tested by test_cli).
if(NOT NNCD_SANITIZE)
  # tools/report.py: the whole report from a tiny study run (tests/data/study_tiny.jsonl).
  add_test(NAME report COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/test_report.py --nncd $<TARGET_FILE:nncd>)
  # tools/study.py + nncd merge + report: shards merge to the unsharded run.
  add_test(NAME study COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/test_study.py --nncd $<TARGET_FILE:nncd>)
  # tools/calibrate_auto.py: the auto backend's prices fitted from synthetic NN_Grow rows.
  add_test(NAME calibrate_auto COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/test_calibrate_auto.py)
endif()

# The Python package (python/), by pytest, against the C++ library and the
# CLI; the package is imported from the build tree.
if(NNCD_PYTHON)
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${PROJECT_SOURCE_DIR}/tests/test_python.py)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
                       "PYTHONPATH=${PROJECT_BINARY_DIR}/python;NNCD_BIN=$<TARGET_FILE:nncd>")
endif()
