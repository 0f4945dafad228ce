# Extra dependencies of fcv_accelerated_flowfc (appended to by the variants' owners).
# The vtk-probe and vtk-resample-to-image peers (vtk_probe_peer.cpp) run VTK's vtkProbeFilter with a
# vtkStaticCellLocator and vtkResampleToImage on the mesh in VTK's form (datasets/vtk_mesh.h).
# Embree 3 (embree-bvh) is linked to every technique.
target_link_libraries(fcv_accelerated_flowfc PUBLIC ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS fcv_accelerated_flowfc MODULES ${VTK_LIBRARIES})
