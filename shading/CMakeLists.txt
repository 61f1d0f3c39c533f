# The shading stage: scene, lights, materials, the lighting equation on the CPU, OSMesa rendering, PNG.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(normals_shading
  src/demo.cpp
  src/exact_render.cpp
  src/image.cpp
  src/lighting.cpp
  src/plan.cpp
  src/prepare.cpp
  src/preview.cpp
  src/render.cpp
  src/scene.cpp
  src/scene_file.cpp
  src/shader_source.cpp
  src/sheet.cpp
)
add_library(normals::shading ALIAS normals_shading)
target_include_directories(normals_shading PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(normals_shading PUBLIC normals_core normals_io
  PRIVATE PNG::PNG $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:normals_warnings>)
# OSMesa's headers only: render.cpp loads the library when it first renders (see there).
target_include_directories(normals_shading PRIVATE ${OSMESA_INCLUDE_DIRS})
# The libraries' one JSON reading layer (io/json_reader.h), internal to them.
target_include_directories(normals_shading PRIVATE ${PROJECT_SOURCE_DIR}/libnormals/src)
set_target_properties(normals_shading PROPERTIES EXPORT_NAME shading POSITION_INDEPENDENT_CODE ON)

# The `shading` component of the package: OSMesa is loaded at run time, so only libpng is a link dependency.
install(TARGETS normals_shading EXPORT normalsShadingTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/normals/shading DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/normals)
install(EXPORT normalsShadingTargets NAMESPACE normals:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)
