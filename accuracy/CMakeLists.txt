# The accuracy harness behind `normals accuracy` and its tests. Internal: it links the peers.
find_package(nlohmann_json REQUIRED)
add_library(normals_accuracy STATIC
  accuracy.cpp
  report.cpp
)
target_include_directories(normals_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(normals_accuracy PUBLIC normals_core PRIVATE normals_peers nlohmann_json::nlohmann_json
                                                                   normals_warnings)
