// The SDOF applications (thesis §6.5.2, Fig. 6.5): each turns a scene's technique fields into
// a Frame of objects with relevances (blur is assigned afterwards by the blur function or a
// camera, sdof_scene.h). One file per application, each registering its builder by the name
// a scene's "application" field gives:
//   "shapes"      procedural rectangles and discs: the benchmark and conformance scene (shapes_app.cpp)
//   "scatterplot" a table's two columns as dots, relevance from a DOI column, e.g. a parcoords
//                 brush file evaluated on the same table (scatterplot_app.cpp)
//   "files"       a directory listing as CSV, relevance by age (files_app.cpp)
//   "chess"       a FEN position, relevance = pieces threatening or covering a square (chess_app.cpp)
//   "map"         vector layers from a GeoJSON file, relevance per layer (map_app.cpp)
//   "volume"      the two-level renderer's objects, one layer each, with their depths (volume_app.cpp)
#pragma once
#include "core/scene.h"
#include "reference/sdof/sdof_frame.h"

#include <functional>
#include <string>
#include <vector>

namespace fcv::sdof {

using ApplicationBuilder = std::function<Frame(const Scene& scene, int threads)>;

void register_application(const std::string& name, ApplicationBuilder builder);
std::vector<std::string> application_names();

// The frame of the scene's "application"; InputError naming the file and field (listing the
// known applications) for an unknown one.
Frame build_application(const Scene& scene, int threads);

namespace detail {
struct ApplicationRegistrar {
  ApplicationRegistrar(const std::string& name, ApplicationBuilder builder) { register_application(name, std::move(builder)); }
};
}  // namespace detail

// FCV_SDOF_APPLICATION(chess, "chess", build_chess); in the application's own .cpp file.
#define FCV_SDOF_APPLICATION(id, name, builder) \
  static ::fcv::sdof::detail::ApplicationRegistrar fcv_sdof_application_##id(name, builder)

}  // namespace fcv::sdof
