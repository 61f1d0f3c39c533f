# The `normals` program. Without CGAL `normals implicit` says it was built without its polygonizer; without
# OpenMesh or CGAL `normals accuracy` runs without those peers.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(normals_cli
  accuracy_command.cpp
  compare_command.cpp
  compute_command.cpp
  demo_command.cpp
  generate_command.cpp
  implicit_command.cpp
  main.cpp
  normals_options.cpp
  parameters.cpp
  preview_command.cpp
  progress_bar.cpp
  render_command.cpp
)
set_target_properties(normals_cli PROPERTIES OUTPUT_NAME normals)
target_link_libraries(normals_cli PRIVATE normals_core normals_io normals_accuracy normals_shading CLI11::CLI11
  nlohmann_json::nlohmann_json normals_warnings)
if(NORMALS_HAVE_CGAL)
  target_link_libraries(normals_cli PRIVATE normals_polygonize)
  target_compile_definitions(normals_cli PRIVATE NORMALS_HAVE_POLYGONIZE)
endif()
target_compile_definitions(normals_cli PRIVATE NORMALS_VERSION="${PROJECT_VERSION}")
install(TARGETS normals_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
