# A project that uses an *installed* nncd the way a user would: ci/test
# installs the release build to a temporary prefix, configures this project
# with CMAKE_PREFIX_PATH=<prefix>, builds it and runs nncd_consumer (and,
# with OMPL, ompl_plain_consumer).
# Not part of the nncd build.
cmake_minimum_required(VERSION 3.22)
project(nncd_consumer LANGUAGES CXX)

find_package(nncd REQUIRED)
message(STATUS "nncd ${nncd_VERSION} found in ${nncd_DIR}")

add_executable(nncd_consumer main.cpp)
target_link_libraries(nncd_consumer PRIVATE nncd::volume)
# A package built with OMPL has nncd::ompl: then the same program also runs
# an OMPL planner on nncd's backend, profiled (one TU, so ci/test's one run
# covers both).
if(TARGET nncd::ompl)
  target_link_libraries(nncd_consumer PRIVATE nncd::ompl)
  target_compile_definitions(nncd_consumer PRIVATE NNCD_CONSUMER_OMPL)
endif()

# A standard OMPL program as OMPL's documentation builds one: the variables
# of OMPL's own config, OMPL_LIBRARIES included (it names Boost's
# filesystem, serialization and system libraries, which ci/install-deps
# installs), with nncd's NN adapter added.
if(TARGET nncd::ompl)
  find_package(ompl REQUIRED)
  add_executable(ompl_plain_consumer ompl_plain.cpp)
  target_include_directories(ompl_plain_consumer PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ompl_plain_consumer PRIVATE ${OMPL_LIBRARIES} nncd::ompl)
endif()
