cmake_minimum_required(VERSION 3.22)
project(nncd VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Nearest-neighbour search and collision detection in sampling-based motion planning")

set(NNCD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(NNCD_TOP_LEVEL ON)
endif()

option(NNCD_WERROR "Treat warnings as errors" ${NNCD_TOP_LEVEL})
option(NNCD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NNCD_NATIVE "Compile the benchmark binary with -march=native" OFF)
option(NNCD_BUILD_TESTS "Build the tests" ${NNCD_TOP_LEVEL})
option(NNCD_BUILD_BENCHMARKS "Build the bench binary" ${NNCD_TOP_LEVEL})
option(NNCD_BUILD_APPS "Build the nncd command-line tool" ${NNCD_TOP_LEVEL})
option(NNCD_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
# The libraries holding the parsers of untrusted input (spec, CSV, .cfg,
# meshes, scenario specs): instrumented for libFuzzer's coverage in NNCD_FUZZ.
set(NNCD_FUZZ_INSTRUMENTED nncd_space nncd_io nncd_scenario)
if(NNCD_FUZZ)
  set(NNCD_BUILD_TESTS OFF)
  set(NNCD_BUILD_BENCHMARKS OFF)
  set(NNCD_BUILD_APPS OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NNCD_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

include(GNUInstallDirs)
include(cmake/nncd_defaults.cmake)
include(cmake/nncd_ompl.cmake)

add_subdirectory(lib)
if(NNCD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(NNCD_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(NNCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NNCD_FUZZ)
  add_subdirectory(fuzz)
endif()

# The package: find_package(nncd) gives nncd::space, nncd::volume, ...
include(CMakePackageConfigHelpers)
set(NNCD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/nncd)
install(EXPORT nncdTargets NAMESPACE nncd:: DESTINATION ${NNCD_CMAKE_DIR})
configure_package_config_file(cmake/nncdConfig.cmake.in ${PROJECT_BINARY_DIR}/nncdConfig.cmake
                              INSTALL_DESTINATION ${NNCD_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/nncdConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/nncdConfig.cmake ${PROJECT_BINARY_DIR}/nncdConfigVersion.cmake
        DESTINATION ${NNCD_CMAKE_DIR})
