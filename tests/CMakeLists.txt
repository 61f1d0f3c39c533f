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
