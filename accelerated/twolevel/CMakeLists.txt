# Extra dependencies of fcv_accelerated_twolevel: the VTK peers (vtk_peers.cpp) render with
# VTK's volume mappers and run themselves out of process through the harness (peer_process.h).
target_link_libraries(fcv_accelerated_twolevel PUBLIC ${VTK_LIBRARIES} fcv_harness)
vtk_module_autoinit(TARGETS fcv_accelerated_twolevel MODULES ${VTK_LIBRARIES})
