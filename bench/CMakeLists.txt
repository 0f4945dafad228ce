# Google Benchmark suites of inner kernels (one concern per file in kernels/), target fcv_bench.
#   build/<dir>/bench/fcv_bench --benchmark_min_time=0.2 --benchmark_out=kernels.json
# `fcv report RESULTS.json --out DIR --bench kernels.json` adds them as a table.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: fcv_bench is not built (apt-get install libbenchmark-dev)")
  return()
endif()
file(GLOB FCV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cpp)
add_executable(fcv_bench ${FCV_BENCH_SOURCES})
target_link_libraries(fcv_bench PRIVATE fcv_core benchmark::benchmark_main)
