# Extra dependencies of fcv_accelerated_rbf: the RBF model and scene types of reference/rbf, and
# OpenCL for the octree-opencl variants (octree_opencl.cpp compiles to nothing without
# FCV_RBF_OPENCL, so FCV_WITH_OPENCL=OFF leaves those variants out).
target_link_libraries(fcv_accelerated_rbf PUBLIC fcv_reference_rbf)
if(FCV_WITH_OPENCL AND TARGET OpenCL::OpenCL)
  target_link_libraries(fcv_accelerated_rbf PUBLIC OpenCL::OpenCL)
  if(TARGET OpenCL::HeadersCpp)
    target_link_libraries(fcv_accelerated_rbf PUBLIC OpenCL::HeadersCpp)
  endif()
  target_compile_definitions(fcv_accelerated_rbf PUBLIC FCV_RBF_OPENCL=1
    CL_HPP_TARGET_OPENCL_VERSION=300 CL_HPP_MINIMUM_OPENCL_VERSION=200)
endif()
# The vtk-gaussian peer (vtk_gaussian_peer.cpp): vtkPointInterpolator with vtkGaussianKernel.
target_link_libraries(fcv_accelerated_rbf PUBLIC ${VTK_LIBRARIES})
