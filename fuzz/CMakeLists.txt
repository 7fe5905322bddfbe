# libFuzzer harnesses (clang): `make fuzz` configures this folder on its own, with ASan and UBSan.
# Only the core sources the readers need are compiled, so the build stays small.
cmake_minimum_required(VERSION 3.18)
project(hyojo_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h REQUIRED)
find_library(OPENBLAS_LIBRARY NAMES openblas REQUIRED)  # the PCA's LAPACK eigensolver

set(CORE ${CMAKE_CURRENT_SOURCE_DIR}/../native/core)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(hyojo_readers STATIC
  ${CORE}/src/hyojo/atomic_file.cpp
  ${CORE}/src/hyojo/mesh/landmarks.cpp ${CORE}/src/hyojo/mesh/mesh_io.cpp ${CORE}/src/hyojo/mesh/ply_header.cpp
  ${CORE}/src/hyojo/model/archive.cpp ${CORE}/src/hyojo/model/classifier.cpp ${CORE}/src/hyojo/model/easing.cpp
  ${CORE}/src/hyojo/model/expressions.cpp ${CORE}/src/hyojo/model/grid_search.cpp ${CORE}/src/hyojo/model/model.cpp
  ${CORE}/src/hyojo/model/model_file.cpp ${CORE}/src/hyojo/model/pca.cpp ${CORE}/src/hyojo/model/svm.cpp
  ${CORE}/src/hyojo/model/transfer_vectors.cpp)
target_include_directories(hyojo_readers PUBLIC ${CORE}/include PRIVATE ${LIBSVM_INCLUDE_DIR})
target_compile_options(hyojo_readers PUBLIC ${SANITIZE} -fsanitize=fuzzer-no-link -g -O1)
target_link_options(hyojo_readers PUBLIC ${SANITIZE})
target_link_libraries(hyojo_readers PUBLIC Eigen3::Eigen PRIVATE ${LIBSVM_LIBRARY} ${OPENBLAS_LIBRARY} OpenMeshCore)

foreach(harness model_file mesh_reader landmarks)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE hyojo_readers)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_model_seed make_model_seed.cpp)
target_include_directories(make_model_seed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cpp_tests)
target_link_libraries(make_model_seed PRIVATE hyojo_readers)
