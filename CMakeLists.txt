# Hyojo: native core (C++17, no Python), its pybind11 module, and the GoogleTest suite.
cmake_minimum_required(VERSION 3.18)
project(hyojo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(HYOJO_BUILD_PYTHON "Build the hyojo._native Python module" ON)
option(BUILD_TESTING "Build the GoogleTest suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(OpenMesh REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
find_path(LIBSVM_INCLUDE_DIR NAMES libsvm/svm.h REQUIRED)
# Eigen hands its large products (the PCA Gram matrix) to OpenBLAS, which picks the
# fastest kernel for the CPU at run time, so one binary is fast everywhere.
find_library(OPENBLAS_LIBRARY NAMES openblas REQUIRED)
find_package(nanoflann QUIET)
# METIS orders the non-rigid ICP's sparse normal equations (nested dissection).
find_library(METIS_LIBRARY NAMES metis REQUIRED)
find_path(METIS_INCLUDE_DIR NAMES metis.h REQUIRED)
# espeak-ng speaks Japanese for the speech stage (a voice, and the reference the aligner warps to).
# Only its header: the library is opened at run time (native/.../speech/espeak_library), so the add-on
# zip needs no espeak-ng to load, and says what to install when a voice is asked for.
find_path(ESPEAK_NG_INCLUDE_DIR NAMES espeak-ng/speak_lib.h REQUIRED)

# `make fuzz`: the core instrumented with ASan, UBSan and libFuzzer's coverage (clang), and the
# harnesses in fuzz/ linked against it.
option(HYOJO_FUZZ "libFuzzer build: the core instrumented, the harnesses in fuzz/" OFF)
if(HYOJO_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(native)

if(HYOJO_FUZZ)
  add_subdirectory(fuzz)
endif()

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(cpp_tests)
endif()
