cmake_minimum_required(VERSION 3.24)
project(fcv VERSION 0.1.0 DESCRIPTION "focus+context volume visualization and RBF benchmark harness" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache, when installed, lets several build folders of one checkout share their objects.
find_program(FCV_CCACHE ccache)
if(FCV_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${FCV_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FCV_CCACHE})
endif()

# The presets build in unity mode (CMAKE_UNITY_BUILD, CMAKE_UNITY_BUILD_BATCH_SIZE sources per
# translation unit): CLI11, nlohmann-json and GoogleTest are then parsed and instantiated once per
# batch instead of once per source, which keeps a clean CI build within its budget on 2 cores.
# So no two sources of one target may define the same name in an anonymous namespace: shared
# helpers go in a header (core/text.h, tests/common/).
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8 CACHE STRING "sources per unity translation unit")

option(FCV_WITH_OPENCL "Build the OpenCL variants (PoCL on the CPU, any OpenCL 2+ platform)" ON)
option(FCV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FCV_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(FCV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FCV_BUILD_BENCH "Build the Google Benchmark suites" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 warns -Wrestrict inside std::string's operator+ ("literal" + std::string&&) at -O2 and
# above, a false positive fixed in GCC 13 (GCC bug 105329); nothing of fcv's is involved.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(FCV_NATIVE)
  add_compile_options(-march=native)
endif()
# The libFuzzer targets (fuzz/README.md) are built beside the sanitizer tests, from the same
# instrumented libraries: with FCV_FUZZ every library is also compiled with libFuzzer's coverage
# instrumentation (without its main; the test programs link the sanitizers' no-op coverage
# callbacks), and each target in fuzz/ links -fsanitize=fuzzer on top. One instrumented build
# serves both.
option(FCV_FUZZ "Build the libFuzzer targets in fuzz/ (clang; with FCV_SANITIZE)" OFF)
if(FCV_FUZZ AND NOT (FCV_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  message(FATAL_ERROR "FCV_FUZZ needs FCV_SANITIZE and clang (libFuzzer): found ${CMAKE_CXX_COMPILER_ID}")
endif()
if(FCV_SANITIZE)
  set(fcv_sanitizers "address,undefined")
  if(FCV_FUZZ)
    set(fcv_sanitizers "fuzzer-no-link,address,undefined")
  endif()
  # (in the flags rather than add_compile_options: the same command lines as a plain
  # -DCMAKE_CXX_FLAGS=-fsanitize=... build, so that ccache shares their objects)
  string(PREPEND CMAKE_CXX_FLAGS "-fsanitize=${fcv_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=undefined ")
  string(PREPEND CMAKE_C_FLAGS "-fsanitize=${fcv_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=undefined ")
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(embree 3 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonTransforms
  IOCore IOLegacy IOXML IOImage IOParallel IOExodus
  FiltersCore FiltersGeneral FiltersPoints ImagingCore
  RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2 InteractionStyle
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
if(FCV_WITH_OPENCL)
  find_package(OpenCLHeaders QUIET)
  find_package(OpenCLHeadersCpp QUIET)
  find_package(OpenCL REQUIRED)
endif()
find_path(VOLPACK_INCLUDE_DIR volpack.h)
find_library(VOLPACK_LIBRARY volpack)
if(VOLPACK_INCLUDE_DIR AND VOLPACK_LIBRARY)
  add_library(volpack::volpack UNKNOWN IMPORTED)
  set_target_properties(volpack::volpack PROPERTIES IMPORTED_LOCATION "${VOLPACK_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${VOLPACK_INCLUDE_DIR}" INTERFACE_LINK_LIBRARIES m)
endif()

# Where fcv finds its bundled data, suites and report scripts at run time (FCV_ROOT overrides).
set(FCV_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")

# ---- core: shared types (volumes, images, cameras, transfer functions, gradients, DOI, scenes, metrics)
file(GLOB FCV_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
# core/brush.cpp compiles under `#pragma GCC optimize("no-trapping-math")` (its block loops
# vectorize only so): on its own, so that the pragma reaches no other source of a unity batch
# and the inline brush maths it vectorizes are compiled under it.
set_source_files_properties(core/brush.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(fcv_core STATIC ${FCV_CORE_SOURCES})
target_include_directories(fcv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fcv_core PUBLIC FCV_VERSION="${PROJECT_VERSION}" FCV_SOURCE_ROOT="${FCV_SOURCE_ROOT}")
# Text (core/text_layer.cpp) is drawn with FreeType.
find_package(Freetype REQUIRED)
target_link_libraries(fcv_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json TBB::tbb
  OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util Freetype::Freetype)

# ---- datasets: readers, procedural generators, the name registry
file(GLOB FCV_DATASET_SOURCES CONFIGURE_DEPENDS datasets/src/*.cpp)
add_library(fcv_datasets STATIC ${FCV_DATASET_SOURCES})
find_package(ZLIB REQUIRED)
target_link_libraries(fcv_datasets PUBLIC fcv_core PRIVATE ${VTK_LIBRARIES} ZLIB::ZLIB)
target_compile_definitions(fcv_datasets PRIVATE FCV_WITH_ZLIB)   # gzip-encoded NRRD data

# ---- techniques: one object library per folder in reference/ and accelerated/.
# Object libraries keep each variant's static registration (core/registry.h) in the link.
set(FCV_TECHNIQUE_LIBS "")
foreach(kind reference accelerated)
  file(GLOB technique_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*)
  foreach(dir ${technique_dirs})
    if(IS_DIRECTORY ${dir})
      get_filename_component(technique ${dir} NAME)
      file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
      if(sources)
        set(lib fcv_${kind}_${technique})
        add_library(${lib} OBJECT ${sources})
        target_link_libraries(${lib} PUBLIC fcv_core fcv_datasets embree)
        if(TARGET volpack::volpack)
          target_link_libraries(${lib} PUBLIC volpack::volpack)   # the shear-warp peer
          target_compile_definitions(${lib} PUBLIC FCV_HAVE_VOLPACK=1)
        endif()
        if(EXISTS ${dir}/CMakeLists.txt)
          add_subdirectory(${dir})   # extra dependencies of that technique (VTK, OpenCL, VolPack)
        endif()
        list(APPEND FCV_TECHNIQUE_LIBS ${lib})
        set_property(GLOBAL APPEND PROPERTY FCV_LIBS_OF_${technique} ${lib})
      endif()
    endif()
  endforeach()
endforeach()

# ---- harness: cases, suites, runner, compare (bench/runner); report generator lives in reports/
file(GLOB FCV_HARNESS_SOURCES CONFIGURE_DEPENDS bench/runner/*.cpp)
if(FCV_HARNESS_SOURCES)
  add_library(fcv_harness STATIC ${FCV_HARNESS_SOURCES})
  target_link_libraries(fcv_harness PUBLIC fcv_core fcv_datasets)
  set(FCV_HARNESS_LIB fcv_harness)
endif()

# ---- the fcv command
file(GLOB FCV_APP_SOURCES CONFIGURE_DEPENDS apps/fcv/*.cpp)
add_executable(fcv ${FCV_APP_SOURCES})
target_link_libraries(fcv PRIVATE fcv_core fcv_datasets ${FCV_TECHNIQUE_LIBS} ${FCV_HARNESS_LIB} CLI11::CLI11 ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS fcv MODULES ${VTK_LIBRARIES})

if(FCV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reports/CMakeLists.txt)
    add_subdirectory(reports)   # the report package's Python unit tests
  endif()
endif()
if(FCV_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(FCV_FUZZ)
  include(fuzz/CMakeLists.txt)   # fuzz_<target> and fuzz_all, in build/<preset>/fuzz/bin
endif()
