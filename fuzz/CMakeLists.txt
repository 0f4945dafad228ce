# libFuzzer targets (issue 14; fuzz/README.md). Included (not a subdirectory) by the top-level
# CMakeLists.txt with FCV_FUZZ (the "sanitize" preset), whose flags build every fcv library with
# -fsanitize=fuzzer-no-link,address,undefined; each target links -fsanitize=fuzzer on top. One
# target per entry point that reads a file.
set(FCV_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
set(FCV_FUZZ_TARGETS "" CACHE INTERNAL "")

function(fcv_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${FCV_FUZZ_DIR}/targets/${name}.cpp)
  set_target_properties(fuzz_${name} PROPERTIES UNITY_BUILD OFF RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz/bin)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR} ${FCV_FUZZ_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} fcv_datasets fcv_core ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS fuzz_${name} MODULES ${VTK_LIBRARIES})
  set(FCV_FUZZ_TARGETS ${FCV_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

# readers (datasets/readers.h)
foreach(t nrrd nrrd_detached nrrd_gzip metaimage vtk_legacy vtk_xml plot3d exodus csv)
  fcv_fuzz_target(${t})
endforeach()
# JSON documents
get_property(fcv_twolevel_libs GLOBAL PROPERTY FCV_LIBS_OF_twolevel)
get_property(fcv_contour_libs GLOBAL PROPERTY FCV_LIBS_OF_contour)
get_property(fcv_rbf_libs GLOBAL PROPERTY FCV_LIBS_OF_rbf)
get_property(fcv_parcoords_libs GLOBAL PROPERTY FCV_LIBS_OF_parcoords)
# Only the reference variants are needed, but each technique's object libraries come as a set
# (reference + accelerated register into one registry); techniques still being written are left out.
fcv_fuzz_target(scene LIBS fcv_reference_twolevel fcv_reference_contour fcv_reference_rbf fcv_reference_parcoords fcv_reference_sdof
                            fcv_reference_flowfc fcv_reference_processvis)
fcv_fuzz_target(rbf_model LIBS fcv_reference_rbf)
fcv_fuzz_target(brush)
fcv_fuzz_target(suite LIBS fcv_harness)
fcv_fuzz_target(results LIBS fcv_harness)
# the new techniques' own formats (sdof: FEN, the file listing, GeoJSON; processvis: the process
# description and stream); sdof's objects come with the twolevel ones (its volume application)
set(fcv_fuzz_sdof fcv_reference_sdof fcv_reference_twolevel)
fcv_fuzz_target(fen LIBS ${fcv_fuzz_sdof})
fcv_fuzz_target(listing LIBS ${fcv_fuzz_sdof})
fcv_fuzz_target(geojson LIBS ${fcv_fuzz_sdof})
fcv_fuzz_target(process_description LIBS fcv_reference_processvis)
fcv_fuzz_target(process_stream LIBS fcv_reference_processvis)

add_custom_target(fuzz_all)
set(deps "")
foreach(t ${FCV_FUZZ_TARGETS})
  list(APPEND deps fuzz_${t})
endforeach()
add_dependencies(fuzz_all ${deps})
