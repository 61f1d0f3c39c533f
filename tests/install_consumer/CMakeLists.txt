# Projects outside this tree that use the installed package through find_package, as a user's would:
#   CONSUMER=core      normals::core and normals::io only (the test configures it with CGAL and OpenMesh
#                      hidden from CMake: they must not be needed);
#   CONSUMER=shading   the shading component, rendering a PNG;
#   CONSUMER=adapters  the openmesh and cgal components.
cmake_minimum_required(VERSION 3.25)
project(normals_install_consumer LANGUAGES CXX)
set(CONSUMER core CACHE STRING "core | shading | adapters")
if(CONSUMER STREQUAL "core")
  find_package(normals 0.1 REQUIRED)
  add_executable(consumer core_consumer.cpp)
  target_link_libraries(consumer PRIVATE normals::core normals::io)
elseif(CONSUMER STREQUAL "shading")
  find_package(normals 0.1 REQUIRED COMPONENTS shading)
  add_executable(consumer shading_consumer.cpp)
  target_link_libraries(consumer PRIVATE normals::shading)
else()
  find_package(normals 0.1 REQUIRED COMPONENTS openmesh cgal)
  add_executable(consumer adapters_consumer.cpp)
  target_link_libraries(consumer PRIVATE normals::openmesh normals::cgal)
endif()
