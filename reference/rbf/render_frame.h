// The geometry and classification every rbf variant shares, so that all of them produce the
// same fragments in the same order and differ only in how they evaluate the field there.
//
// Slices (seed paper §6): `slices` planes orthogonal to the view direction v, equidistant over
// the depth of the model's bounding box, slice 0 the farthest. Slice k holds the points x with
//   (x − c) · v = h − (k + ½) Δ,   Δ = 2h / slices,
// c the box centre and h the box's half depth along v. A pixel's fragments are the slices its
// ray meets inside the box, a contiguous range [begin, end) of k (back to front).
// Cutting plane: one fragment per pixel whose ray meets the plane inside the box.
#pragma once
#include "core/camera.h"
#include "core/image.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <vector>

namespace fcv::rbf {

class RenderFrame {
 public:
  RenderFrame(const Scene& scene, const Model& model, const RbfScene& rbf);

  struct Span {
    int begin = 0, end = 0;  // slices [begin, end) (slices and iso), or [0, 1) when the plane is hit
  };

  const Camera& camera() const { return camera_; }
  const Eigen::Vector3d& box_lo() const { return lo_; }
  const Eigen::Vector3d& box_hi() const { return hi_; }
  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }
  int slices() const { return slices_; }
  double slice_spacing() const { return spacing_; }
  // Depth of slice k along v from the box centre.
  double slice_depth(int k) const { return half_depth_ - (k + 0.5) * spacing_; }

  const Span& span(int x, int y) const { return spans_[std::size_t(y) * std::size_t(width()) + std::size_t(x)]; }
  // Index of the pixel's first fragment in RenderOutput::field (pixels row by row, fragments back to front).
  std::size_t field_offset(int x, int y) const { return offsets_[std::size_t(y) * std::size_t(width()) + std::size_t(x)]; }
  std::size_t fragment_count() const { return offsets_.back(); }

  // World position of fragment k of pixel (x, y) (slice k, or the plane point for k = 0 in plane mode).
  Eigen::Vector3d fragment(int x, int y, int k) const;
  // Every fragment of pixel (x, y), span order, into out[0 .. span.end − span.begin): the same
  // positions as fragment(), with the pixel's ray computed once.
  void fragments(int x, int y, Eigen::Vector3d* out) const;

 private:
  Camera camera_;
  RenderMode mode_;
  Eigen::Vector3d lo_, hi_, centre_, view_;
  int slices_;
  double half_depth_, spacing_;
  Eigen::Vector3d plane_normal_;
  double plane_offset_;
  std::vector<Span> spans_;
  std::vector<std::size_t> offsets_;  // per pixel, plus the total at the end

  double ray_parameter(const Ray& ray, int k) const;  // t of the ray's meeting with slice k or the plane
};

// Colour-table lookup of Fig. 5: u = (f + bias) · scale, then the table; `alpha_step` is the
// slice spacing in units of the table's opacity slices (α' = 1 − (1 − α)^step). Premultiplied.
Eigen::Vector4f classify(const RbfScene& rbf, double value, double alpha_step);
// The opaque colour of a cutting-plane fragment (the table's colour at u).
Eigen::Vector4f plane_colour(const RbfScene& rbf, double value);
// Isosurface shading (§6): headlight Phong of the iso colour with the normal from ∇f.
Eigen::Vector4f iso_colour(const RbfScene& rbf, const Eigen::Vector3d& gradient, const Eigen::Vector3d& view_dir);

// "iso": the front-most fragment of pixel (x, y) with f ≥ isovalue (the alpha test of §6), or −1.
int iso_hit(const RenderFrame& frame, const RbfScene& rbf, const std::vector<double>& field, int x, int y);

// The image from the fragments' values (in RenderOutput::field order): slices composited back to
// front with opacity correction; the plane's colours; or, for "iso", the front-most fragment
// with f ≥ isovalue (the alpha test of §6) shaded with `gradient_at(pixel x, y, position)` there. `hits` counts the
// gradients taken.
Image compose_image(const RenderFrame& frame, const RbfScene& rbf, const std::vector<double>& field,
                    const std::function<Eigen::Vector3d(int x, int y, const Eigen::Vector3d& position)>& gradient_at, int threads,
                    std::size_t* hits = nullptr);

// Back-to-front "over" of a premultiplied colour onto what is behind it.
inline void composite_over(Eigen::Vector4f& behind, const Eigen::Vector4f& front) {
  behind = front + (1.0f - front[3]) * behind;
}
// Front-to-back "under": a premultiplied colour behind what is accumulated so far.
inline void composite_under(Eigen::Vector4f& accumulated, const Eigen::Vector4f& behind) {
  accumulated += (1.0f - accumulated[3]) * behind;
}

}  // namespace fcv::rbf
