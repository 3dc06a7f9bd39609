cmake_minimum_required(VERSION 3.25)
project(curvy VERSION 0.1.0 LANGUAGES CXX)

# Curvy: a support-structure design tool and FFF slicer (see README.md).
option(CURVY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CURVY_BUILD_BENCH "Build benchmarks" ON)
option(CURVY_WERROR "Treat warnings as errors (CI)" OFF)
set(CURVY_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

# Common compile flags for every Curvy target.
add_library(curvy_flags INTERFACE)
target_compile_options(curvy_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
# GCC 12 at -O3 reports bogus -Wrestrict on std::string concatenation (GCC PR 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(curvy_flags INTERFACE -Wno-restrict)
endif()
if(CURVY_WERROR)
  target_compile_options(curvy_flags INTERFACE -Werror)
endif()
if(CURVY_SANITIZE)
  target_compile_options(curvy_flags INTERFACE -fsanitize=${CURVY_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(curvy_flags INTERFACE -fsanitize=${CURVY_SANITIZE})
endif()
target_include_directories(curvy_flags INTERFACE ${CMAKE_SOURCE_DIR}/src)

# One static library per pipeline stage; dependencies are declared, so a
# stage can only include the stages below it.
add_subdirectory(src/curvy/core)
add_subdirectory(src/curvy/geometry)
add_subdirectory(src/curvy/mesh)
add_subdirectory(src/curvy/io)
add_subdirectory(src/curvy/settings)
add_subdirectory(src/curvy/slicing)
add_subdirectory(src/curvy/print)
add_subdirectory(src/curvy/gcode)
add_subdirectory(src/curvy/pipeline)
add_subdirectory(app/cli)

if(CURVY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CURVY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
