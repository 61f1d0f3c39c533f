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
option(NORMALS_BUILD_ADAPTERS "Build what needs OpenMesh or CGAL (adapters, peers, the polygonizer) when they are found" ON)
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
include(GNUInstallDirs)

# OpenMesh and CGAL are optional: without them the library, the shading stage and the program are built, and
# what needs them (their adapters, the peers in `normals accuracy`, the polygonizer of `normals implicit`)
# says it is not built. CMAKE_DISABLE_FIND_PACKAGE_<name> leaves one out on purpose.
set(NORMALS_HAVE_OPENMESH OFF)
set(NORMALS_HAVE_CGAL OFF)
if(NORMALS_BUILD_ADAPTERS)
  find_package(OpenMesh QUIET)
  find_package(CGAL QUIET)
  set(NORMALS_HAVE_OPENMESH ${OpenMesh_FOUND})
  set(NORMALS_HAVE_CGAL ${CGAL_FOUND})
endif()
message(STATUS "normals: OpenMesh ${NORMALS_HAVE_OPENMESH}, CGAL ${NORMALS_HAVE_CGAL}")
# The package's optional components, as built here (cmake/normalsConfig.cmake.in offers these).
set(NORMALS_COMPONENTS shading)
if(NORMALS_HAVE_OPENMESH)
  list(APPEND NORMALS_COMPONENTS openmesh)
endif()
if(NORMALS_HAVE_CGAL)
  list(APPEND NORMALS_COMPONENTS cgal polygonize)
endif()

add_subdirectory(libnormals)
add_subdirectory(peers)
add_subdirectory(accuracy)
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

# The package: the core export set and one per component, and the config that finds each one's dependencies.
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/normalsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/normalsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/normalsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/normalsConfig.cmake ${PROJECT_BINARY_DIR}/normalsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)
