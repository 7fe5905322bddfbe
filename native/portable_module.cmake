# hyojo._native for the add-on zip (bin/package-addon), beside the development module: the same
# objects, linked so that it runs in any Blender on any glibc Linux. What Debian ships as
# position-independent .a is linked in (OpenBLAS, libstdc++); OpenMesh's core and libsvm come as
# static libraries built from Debian's source (in HYOJO_PORTABLE_STATIC_DIR, by
# bin/build-static-libraries).
# METIS and libgomp (whose .a uses local-exec TLS, which a shared object cannot) are copied beside
# the module and found through RUNPATH=$ORIGIN. Eigen calls only OpenBLAS's C BLAS, so its Fortran
# LAPACK (and libgfortran) is never pulled in. Only PyInit__native is exported, so the module's BLAS
# and C++ runtime cannot bind to, or be bound by, Blender's copies.
find_library(OPENBLAS_STATIC NAMES libopenblas.a REQUIRED)
find_library(GOMP_SHARED NAMES libgomp.so.1 REQUIRED)
set(HYOJO_BUNDLED_LIBRARIES ${METIS_LIBRARY} ${GOMP_SHARED})

pybind11_add_module(hyojo_native_portable MODULE $<TARGET_OBJECTS:hyojo_native>)
add_dependencies(hyojo_native_portable hyojo_core)
# Archives by path, not targets: hyojo_core's own (shared) link dependencies must not come along.
# OpenMesh's readers register themselves with its IOManager from static constructors that nothing
# references, so its archive is linked whole (else no file format is known).
target_link_libraries(hyojo_native_portable PRIVATE
  $<TARGET_FILE:hyojo_core> -Wl,--whole-archive ${HYOJO_PORTABLE_STATIC_DIR}/libOpenMeshCore.a -Wl,--no-whole-archive
  ${HYOJO_PORTABLE_STATIC_DIR}/libsvm.a ${OPENBLAS_STATIC}
  ${HYOJO_BUNDLED_LIBRARIES} pthread m)
target_link_options(hyojo_native_portable PRIVATE -static-libstdc++ -Wl,--exclude-libs,ALL
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/portable_module.map -Wl,--enable-new-dtags -Wl,--as-needed)
set_target_properties(hyojo_native_portable PROPERTIES
  OUTPUT_NAME _native
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/portable/hyojo
  BUILD_RPATH "\$ORIGIN")
# Each bundled library is copied under its soname, the name the loader looks for.
foreach(library ${HYOJO_BUNDLED_LIBRARIES})
  get_filename_component(real ${library} REALPATH)
  execute_process(COMMAND objdump -p ${real} COMMAND sed -n "s/^ *SONAME *//p"
                  OUTPUT_VARIABLE soname OUTPUT_STRIP_TRAILING_WHITESPACE)
  add_custom_command(TARGET hyojo_native_portable POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy ${real} $<TARGET_FILE_DIR:hyojo_native_portable>/${soname})
endforeach()
