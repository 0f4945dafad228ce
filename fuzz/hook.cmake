# Included by the "fuzz" configure preset (CMAKE_PROJECT_INCLUDE) right after the top-level
# project() call: it defers including fuzz/CMakeLists.txt to the end of the top-level CMakeLists.txt,
# when fcv_core, fcv_datasets, fcv_harness and the technique object libraries exist. The normal
# presets never include it, so the fuzz targets live only in build/fuzz.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz preset needs clang (libFuzzer): found ${CMAKE_CXX_COMPILER_ID}")
endif()
# (include, not add_subdirectory: no subdirectory may be added during deferred execution)
cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL include "${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt")
