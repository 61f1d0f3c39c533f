find_package(CLI11 REQUIRED)

add_executable(normals_cli
  compute_command.cpp
  main.cpp
  progress_bar.cpp
)
set_target_properties(normals_cli PROPERTIES OUTPUT_NAME normals)
target_link_libraries(normals_cli PRIVATE normals_core normals_io CLI11::CLI11 normals_warnings)
target_compile_definitions(normals_cli PRIVATE NORMALS_VERSION="${PROJECT_VERSION}")
install(TARGETS normals_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
