find_package(GTest REQUIRED)
include(GoogleTest)

add_library(normals_test_support STATIC test_meshes.cpp)
target_link_libraries(normals_test_support PUBLIC normals_core)

add_executable(normals_tests
  determinism_test.cpp
  face_normals_test.cpp
  vertex_normals_test.cpp
)
target_link_libraries(normals_tests PRIVATE normals_core normals_test_support GTest::gtest_main normals_warnings)
gtest_discover_tests(normals_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_io_tests
  obj_test.cpp
  off_test.cpp
  ply_test.cpp
)
target_link_libraries(normals_io_tests PRIVATE normals_io GTest::gtest_main normals_warnings)
gtest_discover_tests(normals_io_tests DISCOVERY_TIMEOUT 60)

add_executable(normals_cli_tests cli_test.cpp)
target_link_libraries(normals_cli_tests PRIVATE normals_io GTest::gtest_main normals_warnings)
target_compile_definitions(normals_cli_tests PRIVATE
  NORMALS_BINARY="$<TARGET_FILE:normals_cli>"
  NORMALS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  NORMALS_VERSION="${PROJECT_VERSION}")
add_dependencies(normals_cli_tests normals_cli)
gtest_discover_tests(normals_cli_tests DISCOVERY_TIMEOUT 60)
