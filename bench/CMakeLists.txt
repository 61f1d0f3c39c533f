# Benchmarks (Google Benchmark), run by hand: scripts/bench.sh. Peers run in the same binary.
if(NOT NORMALS_BUILD_TESTS OR NOT NORMALS_HAVE_OPENMESH OR NOT NORMALS_HAVE_CGAL)
  message(STATUS "bench/ needs the test support and the adapters' dependencies; skipped")
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(normals_bench
  io_bench.cpp
  render_bench.cpp
  vertex_normals_bench.cpp
)
target_link_libraries(normals_bench PRIVATE normals_core normals_io normals_peers normals_shading normals_test_support benchmark::benchmark)
# libnormals/src: the jet's parts, timed apart as references (neighbour_rings.h, quadric_fit.h).
target_include_directories(normals_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/libnormals/src)
# The largest real mesh of the CGAL data, extracted by the tests' normals_cgal_meshes target.
target_compile_definitions(normals_bench PRIVATE NORMALS_CGAL_MESH_DIR="${PROJECT_BINARY_DIR}/cgal-data/data/meshes")
add_dependencies(normals_bench normals_cgal_meshes)
