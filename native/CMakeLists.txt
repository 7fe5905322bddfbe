# hyojo_core: the pure C++ library; hyojo._native: the thin pybind11 layer above it.
file(GLOB_RECURSE HYOJO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/src/*.cpp)
add_library(hyojo_core STATIC ${HYOJO_CORE_SOURCES})
target_include_directories(hyojo_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include
                                      PRIVATE ${LIBSVM_INCLUDE_DIR} ${METIS_INCLUDE_DIR} ${ESPEAK_NG_INCLUDE_DIR})
target_compile_definitions(hyojo_core PUBLIC EIGEN_USE_BLAS)
target_link_libraries(hyojo_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${OPENBLAS_LIBRARY}
                                 PRIVATE ${LIBSVM_LIBRARY} ${METIS_LIBRARY} OpenMeshCore ${CMAKE_DL_LIBS})
if(TARGET nanoflann::nanoflann)
  target_link_libraries(hyojo_core PUBLIC nanoflann::nanoflann)
endif()
target_compile_options(hyojo_core PRIVATE -Wall -Wextra)

# A ThreadSanitizer build (bin/test-tsan) leaves model.cpp uninstrumented: its target_clones
# resolver runs while the program is being loaded, before TSan's runtime exists, and crashes there.
option(HYOJO_TSAN "ThreadSanitizer build: model.cpp without -fsanitize=thread" OFF)
if(HYOJO_TSAN)
  set_source_files_properties(core/src/hyojo/model/model.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=thread)
endif()

if(HYOJO_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB HYOJO_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(hyojo_native MODULE ${HYOJO_BINDING_SOURCES})
  target_link_libraries(hyojo_native PRIVATE hyojo_core)
  # The module lands inside the add-on package, so Blender and /usr/bin/python3 load one binary.
  # A sanitizer build puts its own into a copy of the package (bin/test-sanitize).
  set(HYOJO_MODULE_DIR ${PROJECT_SOURCE_DIR}/addon/hyojo CACHE PATH "where hyojo._native is written")
  set_target_properties(hyojo_native PROPERTIES
    OUTPUT_NAME _native
    LIBRARY_OUTPUT_DIRECTORY ${HYOJO_MODULE_DIR})
endif()

# The add-on zip's self-contained module, when bin/build-static-libraries' folder is given.
if(HYOJO_BUILD_PYTHON AND HYOJO_PORTABLE_STATIC_DIR)
  include(${CMAKE_CURRENT_SOURCE_DIR}/portable_module.cmake)
endif()
