# GoogleTest suite: links hyojo_core only (no Python).
find_package(GTest REQUIRED)
# One test_<unit>.cpp per core source, in the folder that mirrors native/core/src/hyojo/.
file(GLOB_RECURSE HYOJO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# A sanitizer run of some stages (bin/test-tsan) builds only their folders' tests.
set(HYOJO_TEST_FOLDERS "" CACHE STRING "cpp_tests folders to build, e.g. scan;fit (empty: all)")
if(HYOJO_TEST_FOLDERS)
  set(HYOJO_TEST_SOURCES)
  foreach(folder ${HYOJO_TEST_FOLDERS})
    file(GLOB_RECURSE folder_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
    list(APPEND HYOJO_TEST_SOURCES ${folder_tests})
  endforeach()
endif()
add_executable(hyojo_cpp_tests ${HYOJO_TEST_SOURCES})
target_include_directories(hyojo_cpp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hyojo_cpp_tests PRIVATE hyojo_core GTest::gtest GTest::gtest_main)
target_compile_definitions(hyojo_cpp_tests PRIVATE HYOJO_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}")
include(GoogleTest)
gtest_discover_tests(hyojo_cpp_tests DISCOVERY_TIMEOUT 60)

# `make bench`'s sparse Cholesky timing, on the tests' stand-in of the ICP's normal equations.
add_executable(bench_sparse_cholesky ${PROJECT_SOURCE_DIR}/bench/bench_sparse_cholesky.cpp)
target_include_directories(bench_sparse_cholesky PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_sparse_cholesky PRIVATE hyojo_core)
