# Real meshes no one here made: extracted at build time from Debian's libcgal-demo package, never copied into
# the repository. NORMALS_CGAL_MESH_DIR is where they land; the target normals_cgal_meshes extracts them.
set(NORMALS_CGAL_DATA_TARBALL /usr/share/doc/libcgal-dev/data.tar.gz)
set(NORMALS_CGAL_MESH_DIR ${PROJECT_BINARY_DIR}/cgal-data/data/meshes)
set(NORMALS_CGAL_MESHES
  armadillo.off blade.off bunny00.off cheese.off cube-ouvert.off cube-shuffled.off degtri_sliding.off elephant.off
  fandisk.off knot2.off mech-holes-shark.off pig.stl polygon_mesh.off prim.off refined_elephant.off)

if(NOT EXISTS ${NORMALS_CGAL_DATA_TARBALL})
  message(FATAL_ERROR "${NORMALS_CGAL_DATA_TARBALL} is missing: install Debian's libcgal-demo (scripts/setup.sh does)")
endif()
set(outputs "")
set(members "")
foreach(mesh ${NORMALS_CGAL_MESHES})
  list(APPEND outputs ${NORMALS_CGAL_MESH_DIR}/${mesh})
  list(APPEND members data/meshes/${mesh})
endforeach()
add_custom_command(OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/cgal-data
  COMMAND tar -xzf ${NORMALS_CGAL_DATA_TARBALL} -C ${PROJECT_BINARY_DIR}/cgal-data ${members}
  COMMAND ${CMAKE_COMMAND} -E touch ${outputs}
  DEPENDS ${NORMALS_CGAL_DATA_TARBALL}
  COMMENT "Extracting real meshes from libcgal-demo")
add_custom_target(normals_cgal_meshes DEPENDS ${outputs})
