// The scene of two-level volume rendering (thesis ch. 2, TECHNIQUES.md §1) and of contour
// rendering (thesis ch. 3, §2), parsed from the scene file's technique fields and bound to
// the data: objects with their local modes, the global mode, clipping planes, lighting.
// Every field is documented in scenes/twolevel/README.md.
//
// This header is shared by every variant of the two techniques (the reference ray caster in
// this folder, the shear-warp variants in accelerated/), so that they all read a scene the
// same way; the per-mode math of a representative lives in representative.h.
#pragma once
#include "core/gradient.h"
#include "core/scene.h"
#include "core/shading.h"
#include "core/transfer_function.h"
#include "core/volume.h"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fcv {

// Thesis §2.3.2: how one object turns its ray segment into one representative.
enum class LocalMode { Dvr, Mip, Surface, Xray, Contour, Lmip };
// Thesis §2.3.2: how the representatives along a ray combine ("MIP of MIP" for mip).
enum class GlobalMode { Dvr, Mip };
// Thesis §3.2: the ways to project the contour intensity I(P, V) of eq. (3.2).
enum class ContourCompositing { Mip, MipDepthCue, Lmip, Blend };
// Thesis §3.2, "opacity-modulated" blending: opacity from I, or from g with contour-lit colour.
enum class BlendOpacity { Intensity, Surfaceness };

LocalMode parse_local_mode(const std::string& s);  // the mode names of CONTRACT.md
const char* to_string(LocalMode m);

// Thesis §3.2, Fig. 3.2(e): every k-th slice perpendicular to a direction carries g as an
// intensity, projected by MIP into a separate colour channel.
struct LevelLines {
  bool enabled = false;
  Eigen::Vector3d normal{0, 0, 1};  // index coordinates, unit length
  double every = 20;                 // distance between levels, voxels
  double thickness = 1;              // slab thickness of one level, voxels
  Eigen::Vector3d colour{1.0, 0.55, 0.1};
  double scale = 1;                  // the channel's intensity scale; 0 switches it off
};

struct ContourStyle {
  // Surfaceness g(|grad|): a ramp from 0 at surfaceness[0] to 1 at surfaceness[1] (gradient
  // magnitude, world units; with `relative`, fractions of the data set's largest magnitude).
  std::array<double, 2> surfaceness{0.05, 0.25};
  bool relative = true;
  double exponent = 4;  // n of eq. (3.1)
  ContourCompositing compositing = ContourCompositing::Mip;
  double depth_cue = 0.6;        // mip-depth: weight 1 - depth_cue * depth, depth in [0, 1] over the bounding sphere
  double lmip_threshold = 0.3;   // lmip: first local maximum of I above this
  BlendOpacity blend_opacity = BlendOpacity::Intensity;
  double blend_scale = 1;        // blend: opacity per voxel length = blend_scale * (I or g)
  double phong_weight = 0;       // blend: colour = (1 - w) * contour colour + w * Phong
  LevelLines level_lines;
};

// Thesis §2.3.4: per-voxel opacity modulation by a voxel property. The factor is a ramp from
// 0 at range[0] to 1 at range[1] of the property (reversed with `invert`).
struct OpacityModulation {
  enum class Source { None, GradientMagnitude, Distance } source = Source::None;
  std::uint16_t to_label = 0;        // distance: the object whose distance modulates
  std::array<double, 2> range{0, 1}; // gradient: fractions of the largest magnitude when `relative`; distance: world units
  bool relative = true;
  bool invert = false;
  double factor(double property) const;
};

// One object's appearance (thesis §2.4.3: visible, mode, opacity, colour, modulation).
struct ObjectStyle {
  std::string name;
  std::uint16_t label = 0;
  bool visible = true;
  LocalMode mode = LocalMode::Dvr;
  Eigen::Vector3d colour{1, 1, 1};
  double opacity = 1;                      // object-wide opacity, scales the representative
  std::optional<TransferFunction> tf;      // dvr, mip, lmip: colour and opacity per value
  std::optional<double> iso;               // surface: iso-value
  std::optional<double> xray_scale;        // xray: intensity = scale * integral of the value
  std::optional<double> lmip_threshold;    // lmip: first local maximum above this value
  ContourStyle contour;
  OpacityModulation modulation;
  int clipped_from = -1;                   // for the style of a clipped part: the object it came from
  // Pre-classified voxel objects (RTVR's objects, thesis §4.5; reference/twolevel/voxel_objects.h):
  // colour and opacity per voxel from the caller (BoundScene::voxel_colours), no transfer
  // function, no modulation, no further shading. Only with mode dvr; `opacity` still applies.
  bool voxel_colours = false;
};

// A clipping plane cutting chosen objects (thesis §2.3.4, Figs. 2.7, 2.10c). The clipped
// half-space is (p - point) . normal > 0, in continuous voxel-index coordinates.
struct ClipPlane {
  Eigen::Vector3d point{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};
  std::vector<std::uint16_t> labels;       // objects it cuts; empty = all
  // Style index (TwoLevelScene::styles) of the clipped part per object index, -1 = dropped.
  std::vector<int> clipped_style;
  bool applies_to(std::uint16_t label) const;
  double signed_distance(const Eigen::Vector3d& p_index) const { return (p_index - point).dot(normal); }
};

struct TwoLevelScene {
  // The scene's objects first (object_count of them), then one style per clipped part shown
  // in another mode.
  std::vector<ObjectStyle> styles;
  std::size_t object_count = 0;
  bool objects_given = false;              // false: objects are made for every label present
  LocalMode default_mode = LocalMode::Dvr; // mode of objects that name none
  std::vector<ClipPlane> clip_planes;
  GlobalMode global = GlobalMode::Dvr;
  double step_voxels = 0.25;               // fine sampling step, in voxels of the smallest spacing
  GradientEstimator gradient = GradientEstimator::CentralDifference;  // linear regression when any object draws contours
  PhongMaterial material;
  std::optional<double> xray_scale;        // scene-wide default of the objects' xray_scale

  // Index of the style for the object drawn at `label` (-1 = none).
  int style_of_label(std::uint16_t label) const;
  bool needs_gradients() const;
  // Labels whose distance field some object's modulation needs.
  std::vector<std::uint16_t> distance_targets() const;
};

// Parses the technique fields of a twolevel or contour scene (InputError naming the field).
// `default_mode` is dvr for twolevel and contour for contour scenes.
TwoLevelScene parse_twolevel_scene(const Scene& scene, LocalMode default_mode);

// The data a scene renders: the scalar volume and its labels (from the scene's label file,
// its threshold segmentation, or label 1 everywhere when it has neither).
LabelVolume scene_labels(const Scene& scene, const Volume& volume);

// What resolving the defaults needs to know about the data.
struct DataSummary {
  std::array<double, 2> range{0, 1};                                   // the volume's value range
  std::vector<std::pair<std::uint16_t, std::array<double, 2>>> label_ranges;  // value range per label present
  double max_gradient = 1;                                             // largest |grad| (world units)
  double bounding_radius = 1;                                          // world units
  Eigen::Vector3d index_centre{0, 0, 0};                               // centre of the grid, index coordinates
  const std::array<double, 2>* range_of_label(std::uint16_t label) const;
};
DataSummary summarize(const Volume& volume, const LabelVolume& labels, double max_gradient);

// Fills what the scene left to the data: objects for every label (when none were given),
// transfer functions, iso-values and thresholds from the object's value range, relative
// gradient windows made absolute, the x-ray scale. Warns on stderr
// about objects whose label does not occur (they are not drawn).
void resolve_defaults(TwoLevelScene& scene, const DataSummary& data, const std::string& file);

}  // namespace fcv
