// Scene fields of technique "rbf" (documented with examples in scenes/rbf/README.md) and the
// model a scene renders: a model file, or the scene's data set encoded to its tolerance.
//
// Rendering follows the seed paper §6: view-aligned slices composited back to front ("slices"),
// an arbitrary cutting plane ("plane"), or a volumetric isosurface lit from the analytic
// gradient ("iso"). Values reach the colour table after the scale and bias of Fig. 5:
//   u = (f + bias) · scale,   colour = table(u),   alpha corrected for the slice spacing.
#pragma once
#include "core/scene.h"
#include "core/transfer_function.h"
#include "reference/rbf/rbf_model.h"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace fcv::rbf {

// The rbf modes that render the model (TechniqueInfo of reference/rbf/technique.cpp); "encode"
// measures the encoder instead. Variants register for one group or the other.
inline const std::vector<std::string> kRbfRenderModes = {"slices", "plane", "iso"};
inline const std::vector<std::string> kRbfEncodeModes = {"encode"};

enum class RenderMode { Slices, Plane, Iso };
const char* to_string(RenderMode m);  // "slices", "plane", "iso"

// Octree parameters (seed paper §5); read by the accelerated variants, ignored by the reference.
struct OctreeSettings {
  double epsilon = 1e-3;           // ε of r_i = σ_i sqrt(2 ln(|w_i|/ε)), relative to the input's value range
  int max_rbfs_per_cell = 100;     // h: a cell with fewer RBFs is not split
  double min_reduction = 0.1;      // split only if the fullest child holds ≤ (1 − this) of the parent's RBFs
  int max_depth = 8;
  int most_significant = 0;        // n: evaluate only the n most significant RBFs per cell (0 = all)
  bool corner_correction = true;   // with n > 0: omitted part stored at the cell corners, interpolated
  // "per-rbf" (§5): an RBF is left out of a cell where its own contribution stays below ε, so the
  // octree's error is at most (RBFs left out) · ε. "total": a cell also lists, nearest first, the
  // RBFs it needs until those left out add up to less than ε anywhere in the cell: error ≤ ε.
  bool total_bound = false;
  std::vector<int> programs;       // fixed fragment-program sizes (§6.2, e.g. 20..100); empty = one pass of any length
};

struct RbfScene {
  RenderMode mode = RenderMode::Slices;
  int slices = 32;                       // view-aligned slices through the bounding box
  TransferFunction table;                // colour table over u (default: a grey ramp, opacity rising with u)
  double scale = 1, bias = 0;            // u = (f + bias) · scale; default maps the input range onto [0, 1]
  double opacity_slices = 32;            // table opacities are per slice at this slice count (α corrected otherwise)
  Eigen::Vector3d plane_normal{0, 0, 1}; // "plane": unit normal (world)
  double plane_offset = 0;               // "plane": signed distance of the plane from the box centre
  double isovalue = 0;                   // "iso": f ≥ isovalue is inside (the alpha test of §6)
  Eigen::Vector3d iso_color{0.9, 0.8, 0.6};
  OctreeSettings octree;
};

// Parses the rbf fields of `scene` against `model` (the defaults of scale/bias and isovalue come
// from the model's input range). InputError names the file and field.
RbfScene parse_rbf_scene(const Scene& scene, const Model& model);

// The scene's model: "model": {"path": ...} (relative to the scene), or the scene's "dataset"
// encoded with "tolerance" (and optional "max_rbfs", "attribute") through encoder.h; cached for the
// process so that every variant of a case renders the same model.
std::shared_ptr<const Model> load_scene_model(const Scene& scene, int threads);

class RenderFrame;  // render_frame.h

// What every rbf variant's prepare() loads: the scene's model (load_scene_model), its rbf fields
// (parse_rbf_scene) and the frame's fragments (RenderFrame, render_frame.h).
struct LoadedRbfScene {
  std::shared_ptr<const Model> model;
  RbfScene rbf;
  std::shared_ptr<const RenderFrame> frame;
};
LoadedRbfScene load_rbf_scene(const Scene& scene, int threads);

}  // namespace fcv::rbf
