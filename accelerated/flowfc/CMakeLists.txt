# Extra dependencies of fcv_accelerated_flowfc (appended to by the variants' owners).
# The vtk-probe and vtk-resample-to-image peers (vtk_probe_peer.cpp) run VTK's vtkProbeFilter and
# vtkResampleToImage on the mesh in VTK's form (datasets/vtk_mesh.h); the vtk-stream-tracer peers
# (vtk_stream_peer.cpp) need VTK's FiltersFlowPaths (vtkStreamTracer), which the top-level
# find_package does not list; vtk-flying-edges (vtk_contour_peer.cpp) FiltersCore.
# Embree 3 (embree-bvh) is linked to every technique.
find_package(VTK 9.1 REQUIRED COMPONENTS FiltersFlowPaths)
target_link_libraries(fcv_accelerated_flowfc PUBLIC ${VTK_LIBRARIES} VTK::FiltersFlowPaths)
vtk_module_autoinit(TARGETS fcv_accelerated_flowfc MODULES ${VTK_LIBRARIES} VTK::FiltersFlowPaths)
# Part 2's render mode draws through the two-level renderers (reference/flowfc/mapping_compose.h:
# reference/twolevel/voxel_objects.h; table_shearwarp_variant.cpp: accelerated/twolevel's
# shear-warp): the flowfc test binary links those object libraries too (the fcv command has every
# technique's).
set_property(GLOBAL APPEND PROPERTY FCV_LIBS_OF_flowfc fcv_reference_twolevel fcv_accelerated_twolevel)
