# A project outside this tree that uses the installed library through find_package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(normals_install_consumer LANGUAGES CXX)
find_package(normals 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE normals::core normals::io normals::openmesh normals::cgal)
