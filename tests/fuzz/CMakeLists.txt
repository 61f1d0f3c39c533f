# libFuzzer targets, one per reader (clang only): scripts/fuzz.sh builds build-fuzz/ and runs each.
set(normals_fuzz_targets fuzz_gltf_reader fuzz_obj_reader fuzz_off_reader fuzz_ply_reader fuzz_stl_reader
  fuzz_mesh_normals)
foreach(target ${normals_fuzz_targets})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE normals_io)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
