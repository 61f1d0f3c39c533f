# Core: the mesh model and every normal method. Depends on nothing but the standard library and threads.
add_library(normals_core
  src/angular_error.cpp
  src/corner_normals.cpp
  src/face_normals.cpp
  src/face_terms.cpp
  src/fit_starts.cpp
  src/huge_pages.cpp
  src/implicit/gradient.cpp
  src/implicit/implicit_shape.cpp
  src/mesh.cpp
  src/orientation.cpp
  src/parallel.cpp
  src/quadric_fit.cpp
  src/unit_frame.cpp
  src/surfaces/parametric_surface.cpp
  src/surfaces/tessellate.cpp
  src/vertex_corners.cpp
  src/vertex_normals.cpp
  src/methods.cpp
  src/normal_errors.cpp
  src/weld.cpp
)
add_library(normals::core ALIAS normals_core)
target_include_directories(normals_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(normals_core PUBLIC cxx_std_20)
target_link_libraries(normals_core PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:normals_warnings>)
# No errno from sqrt (nothing reads it; the check costs a branch per call). -ffp-contract=off: a fused
# multiply-add rounds differently from a product and a sum, which would break the exact identities the methods
# rely on (a x b == -(b x a), axis-aligned normals exact) and differ between machines.
target_compile_options(normals_core PRIVATE -fno-math-errno -ffp-contract=off)
if(NORMALS_NATIVE_ARCH)
  # The vector units the face pass's loops (corner angles above all) are written for.
  target_compile_options(normals_core PRIVATE -march=native)
endif()
set_target_properties(normals_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)

# I/O: OBJ, PLY and OFF reading and writing into the plain mesh model.
add_library(normals_io
  src/io/confined_file.cpp
  src/io/file_io.cpp
  src/io/file_normals.cpp
  src/io/gltf.cpp
  src/io/gltf_obj.cpp
  src/io/io_error.cpp
  src/io/json_reader.cpp
  src/io/mtl.cpp
  src/io/mesh_file.cpp
  src/io/normals_attribute.cpp
  src/io/obj.cpp
  src/io/off.cpp
  src/io/ply.cpp
  src/io/relative_reference.cpp
  src/io/shape_file.cpp
  src/io/sharp_edges.cpp
  src/io/stl.cpp
  src/io/text_scanner.cpp
)
add_library(normals::io ALIAS normals_io)
# Debian ships tinygltf as a shared library whose CMake package lacks its targets file: link it by name.
# nlohmann's JSON is header-only and used only inside (scenes and shapes): nothing to find for a consumer.
find_package(nlohmann_json REQUIRED)
target_link_libraries(normals_io PUBLIC normals_core
  PRIVATE tinygltf $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:normals_warnings>)
target_include_directories(normals_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(normals_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)

install(TARGETS normals_core normals_io EXPORT normalsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The core headers; the adapters' only with their component.
install(DIRECTORY include/normals DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN adapters EXCLUDE
  PATTERN polygonize.h EXCLUDE)
install(EXPORT normalsTargets NAMESPACE normals:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)

if(NORMALS_HAVE_OPENMESH)
  # OpenMesh adapter: a header template over the user's traits, so it is an interface target.
  add_library(normals_openmesh INTERFACE)
  add_library(normals::openmesh ALIAS normals_openmesh)
  target_link_libraries(normals_openmesh INTERFACE normals_core OpenMeshCore)
  set_target_properties(normals_openmesh PROPERTIES EXPORT_NAME openmesh)
  install(TARGETS normals_openmesh EXPORT normalsOpenMeshTargets)
  install(FILES include/normals/adapters/openmesh.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/normals/adapters)
  install(EXPORT normalsOpenMeshTargets NAMESPACE normals:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)
endif()

if(NORMALS_HAVE_CGAL)
  # CGAL adapter: CGAL is heavy to compile, so it lives in one .cpp and the header only forward-declares.
  add_library(normals_cgal src/adapters/cgal_surface_mesh.cpp)
  add_library(normals::cgal ALIAS normals_cgal)
  target_link_libraries(normals_cgal PUBLIC normals_core PRIVATE CGAL::CGAL $<BUILD_INTERFACE:normals_warnings>)
  set_target_properties(normals_cgal PROPERTIES EXPORT_NAME cgal POSITION_INDEPENDENT_CODE ON)

  # Polygonization of implicit surfaces by CGAL Mesh_3: one translation unit, about a minute and 3 GB to build.
  add_library(normals_polygonize src/implicit/polygonize_mesh3.cpp)
  add_library(normals::polygonize ALIAS normals_polygonize)
  target_link_libraries(normals_polygonize PUBLIC normals_core PRIVATE CGAL::CGAL $<BUILD_INTERFACE:normals_warnings>)
  set_target_properties(normals_polygonize PROPERTIES EXPORT_NAME polygonize POSITION_INDEPENDENT_CODE ON)

  install(TARGETS normals_cgal normals_polygonize EXPORT normalsCgalTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES include/normals/adapters/cgal_surface_mesh.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/normals/adapters)
  install(FILES include/normals/implicit/polygonize.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/normals/implicit)
  install(EXPORT normalsCgalTargets NAMESPACE normals:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/normals)
endif()
