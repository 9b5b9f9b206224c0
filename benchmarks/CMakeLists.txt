find_package(benchmark REQUIRED)
nncd_find_ompl()
if(NOT NNCD_HAVE_OMPL)
  message(FATAL_ERROR "bench needs OMPL (libompl-dev) for its peers; run ci/install-deps")
endif()

# One binary, one file per area; families are named Area/Variant/arg:value.
add_executable(bench bench_main.cpp bench_space.cpp bench_nn.cpp bench_nn_grow.cpp nn_backends.cpp bench_cd.cpp
                     bench_chi.cpp)
target_include_directories(bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench PRIVATE nncd::volume nncd::nn_factory nncd::scenario nncd::local nncd::planner nncd::profile
                      nncd_peers fcl benchmark::benchmark
                      nncd_ompl_imported)
target_compile_definitions(bench PRIVATE NNCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
nncd_target_defaults(bench)
if(NNCD_NATIVE)
  target_compile_options(bench PRIVATE -march=native)
endif()
