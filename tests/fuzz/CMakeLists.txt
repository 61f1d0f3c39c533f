# libFuzzer targets, one per reader (clang only): scripts/fuzz.sh builds build-fuzz/ and runs each.
set(normals_fuzz_targets fuzz_gltf_reader fuzz_mtl_reader fuzz_obj_reader fuzz_off_reader fuzz_ply_reader fuzz_stl_reader
  fuzz_mesh_normals fuzz_shape_reader fuzz_scene_reader)
foreach(target ${normals_fuzz_targets})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE normals_io normals_shading)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
