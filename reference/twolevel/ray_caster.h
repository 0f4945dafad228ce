// The reference of two-level volume rendering and contour rendering: an image-order ray
// caster (thesis §2.3.2 explains 2lVR "by the model of ray casting"; §3.4 names the
// high-quality perspective ray caster of contour rendering).
//
// Per ray: (1) the label sequence splits the ray into segments, one per object crossing,
// with exact boundaries: nearest-label lookup is constant on each voxel's cell, so the ray
// is walked cell by cell (3D DDA) and a segment ends exactly where it leaves its object's
// cells, or where a clipping plane cuts it; (2) each segment is sampled at the fixed fine
// step with trilinear interpolation and reduced to one representative by its object's
// local mode (representative.h), or, for pre-classified voxel objects (voxel_objects.h), by
// DVR of the caller's per-voxel colours; (3) the representatives combine by the global mode.
// Double precision throughout; rows are rendered in parallel, each pixel independently, so
// images do not depend on the thread count.
#pragma once
#include "core/camera.h"
#include "core/gradient.h"
#include "core/image.h"
#include "reference/twolevel/bound_scene.h"
#include "reference/twolevel/representative.h"
#include "reference/twolevel/twolevel_scene.h"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fcv {

// One object crossing of a ray (thesis Fig. 2.4).
struct Segment {
  std::uint16_t label = 0;
  int style = -1;                  // TwoLevelScene::styles; -1: not drawn (no object, or a dropped clipped part)
  double t_enter = 0, t_exit = 0;  // world units along the ray
};

struct RayResult {
  std::vector<Segment> segments;                // every crossing inside the volume, in ray order
  std::vector<Representative> representatives;  // one per segment of a visible object, in ray order
  Rgba pixel = Rgba::Zero();                    // the global combination
  std::size_t samples = 0;                      // volume samples taken
};

class TwoLevelRayCaster {
 public:
  // Binds a parsed scene to its data: resolves the scene's defaults against the data,
  // computes the gradients (when a mode needs them) and the distance fields once.
  // `file` names the scene in warnings. `voxel_colours`: the per-voxel colours of styles
  // drawn with ObjectStyle::voxel_colours (bind_scene, bound_scene.h).
  TwoLevelRayCaster(TwoLevelScene scene, std::shared_ptr<const Volume> volume, LabelVolume labels,
                    const std::string& file, int threads = 0,
                    std::shared_ptr<const VoxelColours> voxel_colours = nullptr);

  // The segments of a ray (world frame of core/camera.h) inside the volume's bounding box.
  std::vector<Segment> segments(const Ray& ray) const;
  // The representative of one drawn segment (style >= 0).
  Representative represent(const Segment& segment, const Ray& ray, std::size_t* samples = nullptr) const;
  // Segments, representatives and pixel of one ray.
  RayResult cast(const Ray& ray) const;
  // The whole image (premultiplied RGBA over transparent black).
  Image render(const Camera& camera, int threads = 0, std::size_t* samples = nullptr) const;

  const TwoLevelScene& scene() const { return scene_; }
  const Volume& volume() const { return *volume_; }
  const LabelVolume& labels() const { return labels_; }
  const DataSummary& summary() const { return summary_; }
  std::size_t model_bytes() const;

 private:
  struct Sampler;  // one ray's view of the data (index-space ray, view direction)

  int classify(int object, std::uint16_t label, const Eigen::Vector3d& p_index) const;
  double modulation(const ObjectStyle& style, const Eigen::Vector3d& p_index) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p_index) const;

  void represent_dvr(const Sampler& s, const ObjectStyle& style, Representative& r) const;
  void represent_voxel_colours(const Sampler& s, const ObjectStyle& style, Representative& r) const;
  Rgba voxel_colour(std::uint16_t label, const Eigen::Vector3d& p_index) const;
  void represent_maximum(const Sampler& s, const ObjectStyle& style, Representative& r) const;
  void represent_surface(const Sampler& s, const ObjectStyle& style, Representative& r) const;
  void represent_xray(const Sampler& s, const ObjectStyle& style, Representative& r) const;
  void represent_contour(const Sampler& s, const ObjectStyle& style, Representative& r) const;

  TwoLevelScene scene_;
  std::shared_ptr<const Volume> volume_;
  LabelVolume labels_;
  GradientField gradients_;                     // empty when no mode needs gradients
  std::map<std::uint16_t, Volume> distances_;   // distance field per modulation target label
  DataSummary summary_;
  std::vector<int> object_of_label_;            // 65536 entries: object index or -1
  double voxel_length_ = 1;                     // world length of one voxel (smallest spacing)
  double step_ = 0.25;                          // world length of the fine step
  std::shared_ptr<const VoxelColours> voxel_colours_;  // null unless a style draws voxel colours
};

}  // namespace fcv
