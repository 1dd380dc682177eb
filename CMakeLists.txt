# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.18)
project(interlock VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(INTERLOCK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(INTERLOCK_TSAN "Build with ThreadSanitizer (clang; tests/tiers/sanitize.sh tsan)" OFF)
option(INTERLOCK_FUZZ "Build the libFuzzer targets (clang; tests/fuzz/run_fuzz.sh) instead of their replay" OFF)
option(INTERLOCK_BENCHMARKS "Build Google Benchmark programs" ON)
# Our own switch: CGAL's CMake package defines BUILD_TESTING=OFF as a cache option.
option(INTERLOCK_TESTS "Build the test suite" ON)
if(INTERLOCK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(INTERLOCK_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(INTERLOCK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "INTERLOCK_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# -Werror=switch: a switch over an enum that misses one of its values (a new shape kind, a new
# normal model) is a compile error, not a silent miscast; none of them has a default: branch.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Werror=switch)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
find_package(fcl REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)

# libccd must be the double-precision build: the narrowphase passes doubles through ccd_real_t.
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${CCD_INCLUDE_DIRS})
check_cxx_source_compiles("
#include <ccd/ccd.h>
#ifndef CCD_DOUBLE
#error libccd is not the double-precision build
#endif
static_assert(sizeof(ccd_real_t) == sizeof(double), \"ccd_real_t must be double\");
int main() { return 0; }" INTERLOCK_CCD_IS_DOUBLE)
if(NOT INTERLOCK_CCD_IS_DOUBLE)
  message(FATAL_ERROR "libccd was built in single precision; install Debian's libccd-dev (double) or rebuild libccd with -DENABLE_DOUBLE_PRECISION=ON")
endif()

add_subdirectory(shapes)
add_subdirectory(contact)
add_subdirectory(integrate)
add_subdirectory(bed)
add_subdirectory(wheel)
add_subdirectory(studies)

if(INTERLOCK_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
