# Extra dependencies of fcv_accelerated_sdof: the frame model, scenes and reference box filter
# of reference/sdof; OpenCV core + imgproc for the opencv-box peer (opencv_box_peer.cpp: Debian's
# libopencv-core-dev / libopencv-imgproc-dev ship the libraries without OpenCVConfig.cmake, so
# they are found by path when find_package has no config); OpenCL for the opencl variant
# (opencl_variant.cpp compiles to its CPU fallback without FCV_SDOF_OPENCL). OpenImageIO (the
# oiio-box peers) comes with fcv_core.
target_link_libraries(fcv_accelerated_sdof PUBLIC fcv_reference_sdof)

find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  target_include_directories(fcv_accelerated_sdof PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(fcv_accelerated_sdof PUBLIC opencv_core opencv_imgproc)
else()
  find_path(FCV_OPENCV_INCLUDE_DIR opencv2/imgproc.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_library(FCV_OPENCV_CORE_LIBRARY opencv_core REQUIRED)
  find_library(FCV_OPENCV_IMGPROC_LIBRARY opencv_imgproc REQUIRED)
  target_include_directories(fcv_accelerated_sdof SYSTEM PUBLIC ${FCV_OPENCV_INCLUDE_DIR})
  target_link_libraries(fcv_accelerated_sdof PUBLIC ${FCV_OPENCV_IMGPROC_LIBRARY} ${FCV_OPENCV_CORE_LIBRARY})
endif()

if(FCV_WITH_OPENCL AND TARGET OpenCL::OpenCL)
  target_link_libraries(fcv_accelerated_sdof PUBLIC OpenCL::OpenCL)
  if(TARGET OpenCL::HeadersCpp)
    target_link_libraries(fcv_accelerated_sdof PUBLIC OpenCL::HeadersCpp)
  endif()
  target_compile_definitions(fcv_accelerated_sdof PUBLIC FCV_SDOF_OPENCL=1
    CL_HPP_TARGET_OPENCL_VERSION=300 CL_HPP_MINIMUM_OPENCL_VERSION=200)
endif()
