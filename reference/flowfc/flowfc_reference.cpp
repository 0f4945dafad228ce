// Variant "reference" of technique "flowfc" (thesis ch. 4, TECHNIQUES.md §3), every mode:
//  - resample: every voxel centre located exactly in the original cells (resample.h
//    ReferenceLocator: binned cell boxes, cell_contains on every candidate, the smallest
//    containing cell ID on shared faces, ties flagged), then the "lookup" attributes and the DOI
//    by lookup through the cell. On the procedural flow the looked-up velocity and pressure are
//    also compared with the analytic field at the voxel centres (datasets/flow_fields.h): the
//    counters *_max_error_vs_analytic (the error of a cell-constant lookup, O(cell size)).
//  - brush: the DOI per cell, row by row (brush_doi_of_row), written on the mesh (.vtu) or as .csv.
//  - scatterplot: the linked view of two attributes with the DOI as colour (scatterplot.h).
// The locator is built in prepare (untimed); model_bytes is its size.
#include "core/error.h"
#include "core/registry.h"
#include "datasets/flow_fields.h"
#include "reference/flowfc/flow_cells.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/reference_modes.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/scatterplot.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace fcv::flowfc {

namespace reference_detail {

// The largest distance between a looked-up array and an analytic field at the voxel centres.
template <class F>
double max_error_vs_analytic(const VoxelGrid& g, const GridArray& a, F analytic) {
  double worst = 0;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const std::size_t v = g.index(i, j, k);
        if (g.cell[v] == kOutsideCell) continue;
        const auto c = g.centre(i, j, k);
        const Eigen::VectorXd exact = analytic(Eigen::Vector3d(c[0], c[1], c[2]));
        double sq = 0;
        for (int comp = 0; comp < a.components; ++comp) {
          const double d = double(a.values[v * std::size_t(a.components) + std::size_t(comp)]) - exact[comp];
          sq += d * d;
        }
        worst = std::max(worst, std::sqrt(sq));
      }
  return worst;
}

class FlowfcReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    // Part 2's modes have references of their own (reference_modes.h).
    const std::string mode = TechniqueRegistry::get("flowfc").mode_of(scene.json, scene.file.string()).name;
    if (mode != "resample" && mode != "brush" && mode != "scatterplot") {
      part2_ = make_reference_for_mode(mode);
      if (!part2_) fail_input(scene.file.string() + ": mode", "mode '" + mode + "' has no reference in this build");
      part2_->prepare(scene, settings);
      return;
    }
    s_ = load_flow_scene(scene);
    if (s_.mode == "resample") {
      geometry_ = grid_over(*s_.mesh, s_.longest_side, s_.file);
      locator_ = std::make_unique<ReferenceLocator>(*s_.mesh, s_.file + ": dataset");
      doi_ = doi_per_cell_reference(s_);
      degenerate_ = degenerate_cell_count(*s_.mesh);
    } else if (s_.mode == "scatterplot") {
      view_ = parse_scatterplot(scene.fields(), *s_.cells, scene.width, scene.height);
      doi_ = doi_per_cell_reference(s_);
    }
  }

  RenderOutput render() override {
    if (part2_) return part2_->render();
    if (s_.mode == "resample") return resample();
    if (s_.mode == "brush") return brush();
    RenderOutput out;
    out.image = render_scatterplot_reference(view_, *s_.cells, doi_, s_.brushes ? &*s_.brushes : nullptr);
    out.counters["cells"] = double(s_.cells->rows());
    return out;
  }

  std::size_t model_bytes() const override {
    if (part2_) return part2_->model_bytes();
    return locator_ ? locator_->bytes() : (s_.cells ? s_.cells->bytes() : 0);
  }

 private:
  RenderOutput resample() const {
    RenderOutput out;
    out.grid = geometry_;
    const LocateStats st = locate_voxels_reference(*locator_, out.grid, threads_);
    lookup_arrays(s_.lookup_cells, s_.mesh->cell_count(), doi_, out.grid, threads_, s_.file);
    const double voxels = double(out.grid.voxels());
    out.counters["voxels"] = voxels;
    out.counters["voxels_inside"] = double(st.voxels_inside);
    out.counters["tie_voxels"] = double(st.tie_voxels);
    out.counters["candidate_tests"] = double(st.candidate_tests);
    out.counters["cells"] = double(s_.mesh->cell_count());
    out.counters["degenerate_cells"] = double(degenerate_);
    out.counters["bytes_per_voxel"] = double(out.grid.bytes()) / std::max(voxels, 1.0);
    out.counters["locator_bytes"] = double(locator_->bytes());
    if (const auto field = flow::flow_field_from_name(s_.analytic_field)) {
      if (const GridArray* v = out.grid.find("velocity"))
        out.counters["velocity_max_error_vs_analytic"] =
            max_error_vs_analytic(out.grid, *v, [&](const Eigen::Vector3d& p) { return Eigen::VectorXd(flow::velocity(*field, p)); });
      if (const GridArray* p = out.grid.find("pressure"))
        out.counters["pressure_max_error_vs_analytic"] = max_error_vs_analytic(
            out.grid, *p, [](const Eigen::Vector3d& x) { return Eigen::VectorXd::Constant(1, flow::pressure(x)); });
    }
    return out;
  }

  RenderOutput brush() const {
    RenderOutput out;
    out.rows = doi_per_cell_reference(s_);
    out.rows_name = "doi";
    out.rows_mesh = s_.mesh;
    double selected = 0, touched = 0;
    for (double d : out.rows) {
      selected += d >= 1.0;
      touched += d > 0.0;
    }
    out.counters["cells"] = double(out.rows.size());
    out.counters["rows_selected"] = selected;
    out.counters["rows_touched"] = touched;
    out.counters["brush_nodes"] = s_.brushes ? double(s_.brushes->nodes.size()) : 0.0;
    return out;
  }

  int threads_ = 0;
  std::unique_ptr<Variant> part2_;  // the reference of a part-2 mode
  FlowScene s_;
  VoxelGrid geometry_;
  std::unique_ptr<ReferenceLocator> locator_;
  std::vector<double> doi_;
  std::size_t degenerate_ = 0;
  ScatterplotView view_;
};

}  // namespace reference_detail

FCV_REGISTER_VARIANT(flowfc_reference, "flowfc", "reference",
                     "exact point location of every voxel centre (barycentric tetrahedra, Newton on other cells), DOI row by row",
                     false, [] { return std::make_unique<reference_detail::FlowfcReference>(); });

}  // namespace fcv::flowfc
