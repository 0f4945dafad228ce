#include "reference/twolevel/bound_scene.h"

#include "core/error.h"
#include "reference/twolevel/distance_field.h"

namespace fcv {

BoundScene bind_scene(TwoLevelScene scene, std::shared_ptr<const Volume> volume, LabelVolume labels,
                      const std::string& file, int threads, std::shared_ptr<const VoxelColours> voxel_colours) {
  for (std::size_t i = 0; i < scene.styles.size(); ++i) {
    const ObjectStyle& style = scene.styles[i];
    if (!style.voxel_colours) continue;
    if (style.mode != LocalMode::Dvr)
      fail_input(file, "objects[" + std::to_string(i) + "]: voxel colours are drawn in mode dvr only, got " +
                           to_string(style.mode));
    if (!voxel_colours || voxel_colours->size() != volume->grid.voxel_count())
      fail_input(file, "objects[" + std::to_string(i) + "] draws voxel colours: expected one colour per voxel (" +
                           std::to_string(volume->grid.voxel_count()) + "), got " +
                           std::to_string(voxel_colours ? voxel_colours->size() : 0));
  }
  BoundScene b;
  b.voxel_colours = std::move(voxel_colours);
  b.scene = std::move(scene);
  b.volume = std::move(volume);
  b.labels = std::move(labels);
  if (b.scene.needs_gradients()) b.gradients = compute_gradients(*b.volume, b.scene.gradient, threads);
  b.summary = summarize(*b.volume, b.labels, b.gradients.g.empty() ? 0.0 : double(b.gradients.max_magnitude));
  resolve_defaults(b.scene, b.summary, file);
  if (b.gradients.g.empty() && b.scene.needs_gradients())  // objects made from the labels may need them
    b.gradients = compute_gradients(*b.volume, b.scene.gradient, threads);
  for (std::uint16_t target : b.scene.distance_targets())
    b.distances[target] = distance_to_label(b.labels, target, threads);
  b.object_of_label.assign(65536, -1);
  for (std::size_t i = 0; i < b.scene.object_count; ++i) b.object_of_label[b.scene.styles[i].label] = int(i);
  b.voxel_length = b.volume->grid.spacing.minCoeff();
  return b;
}

int BoundScene::style_at(int object, int i, int j, int k) const {
  const std::uint16_t label = scene.styles[std::size_t(object)].label;
  const Eigen::Vector3d p(i, j, k);
  for (const ClipPlane& plane : scene.clip_planes)
    if (plane.applies_to(label) && plane.signed_distance(p) > 0) return plane.clipped_style[std::size_t(object)];
  return object;
}

double BoundScene::gradient_magnitude(int i, int j, int k) const {
  return gradients.g.empty() ? 0.0 : double(gradients.at(i, j, k).norm());
}

double BoundScene::modulation(const ObjectStyle& style, int i, int j, int k) const {
  return modulation_factor(
      style.modulation, [&] { return gradient_magnitude(i, j, k); },
      [&](std::uint16_t label) { return double(distances.at(label).at(i, j, k)); });
}

}  // namespace fcv
