# Extra dependencies of fcv_accelerated_processvis: the Graphviz peers (graphviz_peer.cpp) run
# neato's overlap removal in-process through libgvc / libcgraph (libgraphviz-dev, 2.42).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET GLOBAL libgvc)
target_link_libraries(fcv_accelerated_processvis PUBLIC PkgConfig::GVC)
# Where Graphviz keeps its plugins: graphviz_layout.cpp loads neato's first (RTLD_DEEPBIND, see there).
pkg_get_variable(GVC_LIBDIR libgvc libdir)
target_compile_definitions(fcv_accelerated_processvis PRIVATE FCV_GRAPHVIZ_PLUGIN_DIR="${GVC_LIBDIR}/graphviz")
target_link_libraries(fcv_accelerated_processvis PUBLIC ${CMAKE_DL_LIBS})
