cmake_minimum_required(VERSION 3.25)
project(normals VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Accurate, robust and fast surface normals, and the local illumination model to see them")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NORMALS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NORMALS_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(NORMALS_BUILD_ADAPTERS "Build the OpenMesh and CGAL adapters" ON)
option(NORMALS_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(NORMALS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NORMALS_NATIVE_ARCH "Compile the normal methods for this machine's instruction set (-march=native); turn off for binaries that must run elsewhere" ON)

if(NORMALS_BUILD_FUZZERS)
  # Every library object is instrumented for coverage so the fuzzer sees into the readers.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NORMALS_SANITIZE)
  # -g1: line tables are all a sanitizer report needs, and full debug info slows the build (the Mesh_3 unit
  # above all).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# GCC 12's SLP vectorizer drops the float rounding from `v = {float(v.x), float(v.y), float(v.z)}` on a
# double aggregate at -O2 (clang and -O1 are right): a silent wrong result in exactly the float/double
# conversions this project does, so the pass is off for that compiler.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-fno-tree-slp-vectorize)
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(normals_warnings INTERFACE)
target_compile_options(normals_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(Threads REQUIRED)

add_subdirectory(libnormals)
if(NORMALS_BUILD_ADAPTERS)
  add_subdirectory(peers)
  add_subdirectory(accuracy)
endif()
add_subdirectory(shading)
add_subdirectory(cli)

if(NORMALS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NORMALS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(NORMALS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
