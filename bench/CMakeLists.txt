# Google Benchmark suites of inner kernels (one kernel family per file in kernels/, each timed
# per variant: kernels/variants.h), target fcv_bench.
#   build/<dir>/bench/fcv_bench --benchmark_min_time=0.2 --benchmark_out=kernels.json
#   build/<dir>/bench/fcv_bench --benchmark_filter='^rbf/'     # one family
# `fcv report RESULTS.json --out DIR --bench kernels.json` adds them as a table.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: fcv_bench is not built (apt-get install libbenchmark-dev)")
  return()
endif()
file(GLOB FCV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cpp)
add_executable(fcv_bench ${FCV_BENCH_SOURCES})
# The technique libraries, so that a family times each technique's own kernels (shear-warp,
# the reference ray caster, the RBF batch); like fcv, with their VTK and harness dependencies.
target_link_libraries(fcv_bench PRIVATE fcv_core fcv_datasets ${FCV_TECHNIQUE_LIBS} ${FCV_HARNESS_LIB}
  ${VTK_LIBRARIES} benchmark::benchmark_main)
vtk_module_autoinit(TARGETS fcv_bench MODULES ${VTK_LIBRARIES})
# Each family registers its benchmarks from a file-local initializer of the same name, and the
# timings should not depend on which families share a translation unit: one object per file.
set_target_properties(fcv_bench PROPERTIES UNITY_BUILD OFF)
