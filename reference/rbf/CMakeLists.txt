# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (GEMM, stableNorm,
# LDLT rcond, the LM solver) once they are inlined here with -march=native; Eigen's own code,
# not ours, so only that warning is silenced, and only for this library.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(fcv_reference_rbf PRIVATE -Wno-maybe-uninitialized)
endif()
