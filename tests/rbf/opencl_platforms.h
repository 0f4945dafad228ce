// How many OpenCL platforms the ICD loader finds (0 in a build without OpenCL): the only reason a
// test of the OpenCL variants may skip.
#pragma once
#if FCV_RBF_OPENCL
#include <CL/cl.h>
#endif

namespace fcv::rbf::test {

inline unsigned opencl_platforms() {
#if FCV_RBF_OPENCL
  cl_uint n = 0;
  if (clGetPlatformIDs(0, nullptr, &n) != CL_SUCCESS) return 0;  // CL_PLATFORM_NOT_FOUND_KHR: none installed
  return n;
#else
  return 0;
#endif
}

}  // namespace fcv::rbf::test
