# The suite covers the whole build: the peers, the adapters and the polygonizer are tested with the rest.
if(NOT NORMALS_HAVE_OPENMESH OR NOT NORMALS_HAVE_CGAL)
  message(STATUS "tests/ needs OpenMesh and CGAL (the peers, adapters and polygonizer are tested); skipped")
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(normals_test_support STATIC test_support.cpp)
target_link_libraries(normals_test_support PUBLIC normals_core)

add_executable(normals_tests
  corner_normals_test.cpp
  determinism_test.cpp
  face_normals_test.cpp
  fast_path_test.cpp
  fit_test.cpp
  normal_errors_test.cpp
  implicit_test.cpp
  orientation_weld_test.cpp
  parallel_test.cpp
  surfaces_test.cpp
  vertex_normals_test.cpp
)
target_link_libraries(normals_tests PRIVATE normals_core normals_test_support GTest::gtest_main normals_warnings)
target_include_directories(normals_tests PRIVATE ${PROJECT_SOURCE_DIR}/libnormals/src)  # geometry.h
gtest_discover_tests(normals_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_io_tests
  corpus_test.cpp
  file_normals_test.cpp
  hostile_input_test.cpp
  shape_file_test.cpp
  mtl_test.cpp
  obj_test.cpp
  off_test.cpp
  ply_test.cpp
  sharp_edges_test.cpp
  stl_test.cpp
  text_scanner_test.cpp
)
target_link_libraries(normals_io_tests PRIVATE normals_io normals_test_support tinygltf GTest::gtest_main normals_warnings)
target_compile_definitions(normals_io_tests PRIVATE NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(normals_io_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_cli_tests cli_test.cpp)
target_link_libraries(normals_cli_tests PRIVATE normals_io normals_shading normals_test_support GTest::gtest_main
                                                normals_warnings)
target_compile_definitions(normals_cli_tests PRIVATE
  NORMALS_BINARY="$<TARGET_FILE:normals_cli>"
  NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  NORMALS_VERSION="${PROJECT_VERSION}")
add_dependencies(normals_cli_tests normals_cli)
gtest_discover_tests(normals_cli_tests DISCOVERY_TIMEOUT 60)

include(${PROJECT_SOURCE_DIR}/cmake/cgal_data.cmake)
add_executable(normals_real_mesh_tests real_mesh_test.cpp)
target_link_libraries(normals_real_mesh_tests PRIVATE normals_io normals_test_support GTest::gtest_main normals_warnings)
list(JOIN NORMALS_CGAL_MESHES "," cgal_mesh_list)
target_compile_definitions(normals_real_mesh_tests PRIVATE
  NORMALS_CGAL_MESH_DIR="${NORMALS_CGAL_MESH_DIR}"
  NORMALS_CGAL_MESHES="${cgal_mesh_list}")
add_dependencies(normals_real_mesh_tests normals_cgal_meshes)
gtest_discover_tests(normals_real_mesh_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_shading_tests shading_test.cpp)
target_link_libraries(normals_shading_tests PRIVATE normals_shading normals_test_support GTest::gtest_main
                                                    normals_warnings)
target_compile_definitions(normals_shading_tests PRIVATE NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(normals_shading_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_accuracy_tests accuracy_test.cpp)
target_link_libraries(normals_accuracy_tests PRIVATE normals_accuracy normals_test_support GTest::gtest_main
                                                     normals_warnings)
# One process for all its tests: they share one run of the harness's grid (several seconds, minutes under the
# sanitizers), which a process per test would repeat.
add_test(NAME accuracy_harness COMMAND normals_accuracy_tests)

add_executable(normals_polygonize_tests polygonize_test.cpp)
target_link_libraries(normals_polygonize_tests PRIVATE normals_polygonize normals_test_support GTest::gtest_main
                                                       normals_warnings)
gtest_discover_tests(normals_polygonize_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_hard_case_peer_tests hard/peers_on_hard_cases_test.cpp)
target_link_libraries(normals_hard_case_peer_tests PRIVATE normals_io normals_peers GTest::gtest_main normals_warnings)
target_compile_definitions(normals_hard_case_peer_tests PRIVATE NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(normals_hard_case_peer_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_adapter_tests adapters_test.cpp)
target_link_libraries(normals_adapter_tests PRIVATE normals_openmesh normals_cgal normals_test_support CGAL::CGAL GTest::gtest_main)
gtest_discover_tests(normals_adapter_tests DISCOVERY_TIMEOUT 60)

if(NOT NORMALS_SANITIZE)  # an instrumented static library cannot be linked by an uninstrumented consumer
  add_test(NAME install_and_find_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# The generator of data/hard/ (checked in; rerun by hand after changing a case).
add_executable(make_hard_cases hard/make_hard_cases.cpp)
target_link_libraries(make_hard_cases PRIVATE normals_warnings)

# The hard-case corpus against MPFR references.
add_executable(normals_hard_case_tests hard/hard_cases_test.cpp hard/reference.cpp)
target_include_directories(normals_hard_case_tests PRIVATE ${PROJECT_SOURCE_DIR}/libnormals/src  # fan_gatherer.h
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(normals_hard_case_tests PRIVATE normals_io normals_test_support mpfr gmp GTest::gtest_main
                                                      normals_warnings)
target_compile_definitions(normals_hard_case_tests PRIVATE NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(normals_hard_case_tests DISCOVERY_TIMEOUT 60)
