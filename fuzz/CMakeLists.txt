# libFuzzer harnesses (clang), added by the top-level build with HYOJO_FUZZ=ON (`make fuzz`): they
# link hyojo_core itself, built with ASan, UBSan and the fuzzer's coverage, so the harnesses read
# with exactly the sources the add-on does and cannot miss one the core adds.
foreach(harness model_file mesh_reader landmarks)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE hyojo_core)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_model_seed make_model_seed.cpp)
target_include_directories(make_model_seed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cpp_tests)
target_link_libraries(make_model_seed PRIVATE hyojo_core)

# fuzz/run finds them at the top of the build folder.
set_target_properties(fuzz_model_file fuzz_mesh_reader fuzz_landmarks make_model_seed PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
