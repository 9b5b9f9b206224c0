find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The commands as a library, so that tests can run them in-process.
add_library(nncd_cli STATIC cli.cpp radius_command.cpp nn_command.cpp collide_command.cpp scene_command.cpp
            plan_command.cpp plan_ompl_stack.cpp merge_command.cpp list_command.cpp problem_args.cpp
            study_shards.cpp ompl_log_export.cpp gbench_export.cpp)
target_include_directories(nncd_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nncd_cli PUBLIC nncd::volume nncd::nn_factory nncd::io nncd::scenario nncd::planner nncd::profile PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
nncd_target_defaults(nncd_cli)
# `nncd plan --stack ompl` runs OMPL's planners when OMPL is found (as in CI).
if(TARGET nncd_ompl)
  target_link_libraries(nncd_cli PRIVATE nncd_ompl)
  target_compile_definitions(nncd_cli PRIVATE NNCD_CLI_HAVE_OMPL)
endif()
# Every command parses these two large header-only libraries: parse them once.
target_precompile_headers(nncd_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)

add_executable(nncd main.cpp)
target_link_libraries(nncd PRIVATE nncd_cli)
nncd_target_defaults(nncd)
install(TARGETS nncd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
