# The CLI's accuracy harness runs the peers: without the adapters' dependencies there is no CLI.
if(NOT NORMALS_BUILD_ADAPTERS)
  message(STATUS "cli/ needs the adapters' dependencies (the accuracy harness runs the peers); skipped")
  return()
endif()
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
  progress_bar.cpp
  render_command.cpp
  shape_file.cpp
)
set_target_properties(normals_cli PROPERTIES OUTPUT_NAME normals)
target_link_libraries(normals_cli PRIVATE normals_core normals_io normals_accuracy normals_shading normals_polygonize CLI11::CLI11
  nlohmann_json::nlohmann_json normals_warnings)
target_compile_definitions(normals_cli PRIVATE NORMALS_VERSION="${PROJECT_VERSION}")
install(TARGETS normals_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
