cmake_minimum_required(VERSION 3.25)
project(aidrive VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(AIDRIVE_WITH_ROS "Build the ROS 1 I/O block (plant/ros) when ROS is found" ON)
option(AIDRIVE_WITH_ROS2 "Build the ROS 2 I/O block over Cyclone DDS (plant/ros2) when Cyclone is found" ON)
option(AIDRIVE_WITH_PYTHON "Build the Python package (python/) when pybind11 and Python 3 are found" ON)
option(AIDRIVE_TESTS "Build the tests" ON)
option(AIDRIVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Precompiled headers: Eigen is most of the compile time of a translation unit here, and CI
# builds the tree twice (normal and ASan) from scratch. Libraries only: in the tests, gcc 12
# with a precompiled Catch2 and Eigen reported false -Warray-bounds in libstdc++ and lost
# <cmath> under ROS's include paths.
option(AIDRIVE_PCH "Precompile Eigen for each library" ON)
option(AIDRIVE_FUZZ "Build the libFuzzer target tests/fuzz and instrument every library for it (clang++ only)" OFF)
# CI sets this (scripts/setup.sh, scripts/test.sh): what a developer's build may skip
# with a warning (ROS 1 missing, heap-allocation counting unavailable) is an error here,
# so a lost dependency cannot make tests vanish while CI stays green.
option(AIDRIVE_REQUIRE_ALL "Fail when ROS 1, Cyclone DDS, Ceres (aidrive fit), NLopt (aidrive tune), the Python package's dependencies or the tests' allocation counting is unavailable" OFF)
if(AIDRIVE_REQUIRE_ALL AND NOT AIDRIVE_WITH_ROS)
  message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs AIDRIVE_WITH_ROS=ON")
endif()
if(AIDRIVE_REQUIRE_ALL AND NOT AIDRIVE_WITH_ROS2)
  message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs AIDRIVE_WITH_ROS2=ON")
endif()
if(AIDRIVE_REQUIRE_ALL AND NOT AIDRIVE_WITH_PYTHON)
  message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs AIDRIVE_WITH_PYTHON=ON")
endif()
if(AIDRIVE_WITH_ROS2)
  # idlc generates the ROS 2 message types as C (plant/ros2); CMake enables a language
  # at the top level only.
  enable_language(C)
endif()

# Every dependency is a Debian 12 package (see scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# aidrive fit (analysis/fit*.cpp): nonlinear least squares by Ceres (libceres-dev). Without it
# a developer's build leaves the command out with a warning; CI requires it.
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  if(AIDRIVE_REQUIRE_ALL)
    message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs Ceres (libceres-dev) for aidrive fit")
  endif()
  message(WARNING "aidrive: Ceres not found (libceres-dev): aidrive fit is not built")
endif()
# NLopt (libnlopt-cxx-dev: nlopt.hpp over the C library's NLoptConfig.cmake): the optimiser
# of `aidrive tune` (analysis/tune*.cpp); without it aidrive is built without `tune`.
find_package(NLopt CONFIG)
find_file(AIDRIVE_NLOPT_HPP nlopt.hpp)
if(NOT NLopt_FOUND OR NOT TARGET NLopt::nlopt OR NOT AIDRIVE_NLOPT_HPP)
  set(AIDRIVE_WITH_TUNE OFF)
  if(AIDRIVE_REQUIRE_ALL)
    message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON needs NLopt with its C++ header (libnlopt-cxx-dev)")
  endif()
  message(WARNING "aidrive: NLopt (libnlopt-cxx-dev) not found: building without `aidrive tune`")
else()
  set(AIDRIVE_WITH_TUNE ON)
endif()
if(AIDRIVE_WITH_PYTHON)
  include(cmake/python.cmake)
endif()

if(AIDRIVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(AIDRIVE_FUZZ)
  # Coverage instrumentation for libFuzzer plus ASan/UBSan on every library.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings as errors on our code only (dependencies come in as SYSTEM includes).
set(AIDRIVE_WARNINGS -Wall -Wextra -Werror)
if(AIDRIVE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # gcc 12 with -fsanitize=address reports false "may be used uninitialized"
  # warnings inside libstdc++ (<regex>, via Catch2); the sanitizers check this at run time.
  list(APPEND AIDRIVE_WARNINGS -Wno-maybe-uninitialized)
endif()

# aidrive_precompile(target [header...]): Eigen/Dense and the given headers are precompiled
# for the target's own sources (never for consumers: PRIVATE).
function(aidrive_precompile target)
  if(AIDRIVE_PCH)
    target_precompile_headers(${target} PRIVATE <Eigen/Dense> <string> <vector> ${ARGN})
  endif()
endfunction()

add_subdirectory(engine)
add_subdirectory(expr)
add_subdirectory(analysis)
add_subdirectory(blocks)
add_subdirectory(plant)
add_subdirectory(engine/cli)
if(AIDRIVE_PYTHON_FOUND)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(AIDRIVE_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AIDRIVE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
