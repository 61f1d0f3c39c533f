# The shading stage (scene, lights, materials, the lighting equation, OSMesa rendering) is built by its own
# issue; until then it is an empty interface target so that the layout and the dependency edge exist.
add_library(normals_shading INTERFACE)
add_library(normals::shading ALIAS normals_shading)
target_link_libraries(normals_shading INTERFACE normals_core)
