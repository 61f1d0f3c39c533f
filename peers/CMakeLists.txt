# The peers (OpenMesh, CGAL) behind a plain interface, for the benchmarks and the CLI's accuracy harness.
# Internal: built only with the adapters' dependencies, never installed.
add_library(normals_peers STATIC
  cgal_peer.cpp
  openmesh_peer.cpp
  peers.cpp
)
target_include_directories(normals_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(normals_peers PUBLIC normals_core PRIVATE OpenMeshCore CGAL::CGAL normals_warnings)
