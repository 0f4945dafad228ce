# Extra dependencies of fcv_accelerated_parcoords: the vtk-chart peer (vtk_chart_peer.cpp) draws
# with VTK's vtkChartParallelCoordinates (ChartsCore, ViewsContext2D, RenderingContextOpenGL2),
# and both peers (vtk-chart, plotly) run child processes through the harness (peer_process.h).
target_link_libraries(fcv_accelerated_parcoords PUBLIC ${VTK_LIBRARIES} fcv_harness)
vtk_module_autoinit(TARGETS fcv_accelerated_parcoords MODULES ${VTK_LIBRARIES})
