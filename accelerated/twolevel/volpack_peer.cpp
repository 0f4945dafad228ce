// The VolPack peer (Lacroute's own shear-warp library, Debian libvolpack1): variant `volpack`
// of the twolevel technique, for single-object DVR scenes only. Same data, classification and
// image size as the shear-warp variants: the object's transfer function becomes VolPack's
// per-voxel opacity (pre-classified, run-length encoded once in prepare()), the object's
// membership a second classification field (VolPack multiplies them), the Phong headlight a
// lookup shader over VolPack's 13-bit normals (filled per frame, as vpShadeTable would).
// VolPack is single-threaded, composites at volume resolution with 8-bit opacities and warps
// to the image (TOOLCHAIN.md). Its depth order needs the viewing z mirrored (TOOLCHAIN.md,
// "Peer pitfalls"): the view matrix below maps the viewing direction to +z.
//
// The peer is configured for speed as VolPack's users configure it, with the same thresholds
// as `shearwarp-ert` so that the comparison is fair (issue 11): early ray termination at
// kTerminationOpacity (VP_MAX_RAY_OPACITY defaults to 1.0, which never terminates a ray), and
// VP_MIN_VOXEL_OPACITY at 0, the rule of the shear-warp's voxel lists (they keep every member
// voxel of opacity > 0, voxel_lists.h; VolPack discards voxels of opacity <= the threshold, so
// 0 keeps the same voxels; the manual's suggested 0.05 would skip voxels shearwarp-ert draws).
// Both thresholds, read back from the context, go into the record's "details".
#include "accelerated/twolevel/shearwarp_variant.h"
#include "core/error.h"

#ifdef FCV_HAVE_VOLPACK
#include <malloc.h>
#include <volpack.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <sstream>
#include <string>

namespace fcv::shearwarp {

namespace {

struct VolPackVoxel {
  short normal;           // VolPack's encoded normal (vpNormalIndex)
  unsigned char density;  // the value, quantized to 8 bits over the data range
  unsigned char member;   // 1 inside the object
};
constexpr int kNormalField = 0, kDensityField = 1, kMemberField = 2;
// VP_MIN_VOXEL_OPACITY: voxels of opacity <= this are dropped at classification; 0 drops the
// exactly transparent ones only, as the shear-warp's voxel lists do (voxel_lists.h).
constexpr double kMinVoxelOpacity = 0.0;

class VolPackPeer : public Variant {
 public:
  ~VolPackPeer() override {
    if (vpc_) vpDestroyContext(vpc_);
  }

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    (void)settings;  // single-threaded library
    TwoLevelScene parsed = parse_twolevel_scene(scene, LocalMode::Dvr);
    SceneData data = load_scene_data(scene);
    bound_ = std::make_unique<BoundScene>(
        bind_scene(std::move(parsed), data.volume, std::move(data.labels), scene.file.string(), settings.threads));
    const TwoLevelScene& s = bound_->scene;
    const std::string file = scene.file.string();
    int drawn = 0;
    for (const auto& st : s.styles) drawn += st.visible;
    if (drawn != 1 || s.styles.size() != 1 || s.styles[0].mode != LocalMode::Dvr || !s.clip_planes.empty() ||
        s.styles[0].modulation.source != OpacityModulation::Source::None)
      fail_input(file + ": objects", "the volpack peer renders single-object DVR scenes only (one visible object in "
                                     "mode dvr, no clipping planes, no opacity modulation); this scene is not one");
    if (scene.camera.projection != Projection::Orthographic)
      fail_input(file + ": camera.projection", "the volpack peer renders orthographic views only");
    style_ = &s.styles[0];
    camera_.emplace(scene.camera, bound_->grid().bounding_radius(), scene.width, scene.height);

    const Grid& g = bound_->grid();
    const Volume& v = *bound_->volume;
    lo_ = bound_->summary.range[0];
    span_ = std::max(bound_->summary.range[1] - lo_, 1e-12);
    voxels_.resize(g.voxel_count());
    for (std::size_t n = 0; n < voxels_.size(); ++n) {
      VolPackVoxel& x = voxels_[n];
      x.density = (unsigned char)std::lround(std::clamp((v.values[n] - lo_) / span_, 0.0, 1.0) * 255.0);
      x.member = bound_->labels.labels[n] == style_->label ? 1 : 0;
      const Eigen::Vector3d normal = bound_->gradients.g.empty() ? Eigen::Vector3d::Zero()
                                                                  : normal_from_gradient(bound_->gradients.g[n].cast<double>());
      x.normal = short(normal.isZero() ? vpNormalIndex(0, 0, 1) : vpNormalIndex(normal.x(), normal.y(), normal.z()));
    }
    vpc_ = vpCreateContext();
    check(vpSetd(vpc_, VP_MAX_RAY_OPACITY, kTerminationOpacity), "VP_MAX_RAY_OPACITY");
    check(vpSetd(vpc_, VP_MIN_VOXEL_OPACITY, kMinVoxelOpacity), "VP_MIN_VOXEL_OPACITY");
    check(vpGetd(vpc_, VP_MAX_RAY_OPACITY, &max_ray_opacity_), "VP_MAX_RAY_OPACITY");
    check(vpGetd(vpc_, VP_MIN_VOXEL_OPACITY, &min_voxel_opacity_), "VP_MIN_VOXEL_OPACITY");
    check(vpSetVolumeSize(vpc_, g.dims[0], g.dims[1], g.dims[2]), "vpSetVolumeSize");
    check(vpSetVoxelSize(vpc_, sizeof(VolPackVoxel), 3, 1, 2), "vpSetVoxelSize");
    check(vpSetVoxelField(vpc_, kNormalField, sizeof(short), offsetof(VolPackVoxel, normal), VP_NORM_MAX), "normal field");
    check(vpSetVoxelField(vpc_, kDensityField, 1, offsetof(VolPackVoxel, density), 255), "density field");
    check(vpSetVoxelField(vpc_, kMemberField, 1, offsetof(VolPackVoxel, member), 1), "member field");
    const int xstride = int(sizeof(VolPackVoxel));
    check(vpSetRawVoxels(vpc_, voxels_.data(), int(voxels_.size() * sizeof(VolPackVoxel)), xstride,
                         xstride * g.dims[0], xstride * g.dims[0] * g.dims[1]),
          "vpSetRawVoxels");
    // Classification: the transfer function's opacity per 8-bit value, times membership.
    for (int q = 0; q < 256; ++q) density_table_[q] = (*style_->tf)(lo_ + span_ * q / 255.0)[3];
    member_table_[0] = 0;
    member_table_[1] = 1;
    check(vpSetClassifierTable(vpc_, 0, kDensityField, density_table_, sizeof(density_table_)), "density table");
    check(vpSetClassifierTable(vpc_, 1, kMemberField, member_table_, sizeof(member_table_)), "member table");
    const std::size_t heap_before = heap_in_use();
    check(vpClassifyVolume(vpc_), "vpClassifyVolume");
    const std::size_t heap_after = heap_in_use();
    classified_bytes_ = heap_after > heap_before ? heap_after - heap_before : 0;
    // Colour: VolPack's lookup shader has one colour per material: the transfer function's
    // colour where it is most opaque.
    double best = -1, at = lo_;
    for (int q = 0; q < 256; ++q)
      if (density_table_[q] > best) best = density_table_[q], at = lo_ + span_ * q / 255.0;
    colour_ = (*style_->tf)(at).head<3>().cast<double>();
    check(vpSetLookupShader(vpc_, 3, 1, kNormalField, &shade_table_[0][0], sizeof(shade_table_), 0, nullptr, 0),
          "vpSetLookupShader");
    image_.resize(std::size_t(scene.width) * std::size_t(scene.height) * 4);
    check(vpSetImage(vpc_, image_.data(), scene.width, scene.height, scene.width * 4, VP_RGBA), "vpSetImage");
    set_view();
  }

  RenderOutput render() override {
    // The shading table for this view (Phong headlight, as the other variants).
    const Eigen::Vector3d view = camera_->view_dir();
    for (int n = 0; n <= VP_NORM_MAX; ++n) {
      double x, y, z;
      vpNormal(n, &x, &y, &z);
      const Eigen::Vector3d c = phong_headlight(colour_, Eigen::Vector3d(x, y, z).normalized(), view, bound_->scene.material);
      for (int i = 0; i < 3; ++i) shade_table_[n][i] = float(255.0 * std::min(c[i], 1.0));  // VolPack's colour scale
    }
    check(vpRenderClassifiedVolume(vpc_), "vpRenderClassifiedVolume");
    RenderOutput out;
    out.image = Image(camera_->width(), camera_->height());
    // VolPack's image rows run bottom-up; fcv's top-down. Its colours are premultiplied.
    for (int y = 0; y < camera_->height(); ++y) {
      const unsigned char* row = &image_[std::size_t(camera_->height() - 1 - y) * std::size_t(camera_->width()) * 4];
      for (int x = 0; x < camera_->width(); ++x) {
        float* p = out.image.at(x, y);
        for (int c = 0; c < 4; ++c) p[c] = row[x * 4 + c] / 255.0f;
      }
    }
    out.counters["voxels"] = double(voxels_.size());
    out.details = {{"max_ray_opacity", max_ray_opacity_}, {"min_voxel_opacity", min_voxel_opacity_},
                   {"classified_bytes", classified_bytes_}, {"raw_voxel_bytes", voxels_.size() * sizeof(VolPackVoxel)}};
    return out;
  }

  // What VolPack renders from: the run-length encodings of the classified volume, one per
  // principal axis (Lacroute & Levoy §4.1), which vpClassifyVolume builds inside the context.
  // VolPack has no query for their size, so it is the heap's growth across that call (glibc's
  // mallinfo2, mmapped blocks included; prepare() runs alone). Under a sanitizer's allocator
  // mallinfo2 reports nothing: then the raw voxels it classified from (4 B per voxel) stand in.
  std::size_t model_bytes() const override {
    return classified_bytes_ > 0 ? classified_bytes_ : voxels_.size() * sizeof(VolPackVoxel);
  }

 private:
  void check(vpResult r, const char* what) const {
    if (r != VP_OK)
      throw std::runtime_error(std::string("volpack: ") + what + ": " + vpGetErrorString(vpGetError(vpc_)));
  }

  // VolPack's object space: the volume centred at the origin, its largest side of length 1.
  // Model: object -> fcv's centred world frame; view: world -> (right, up, view direction);
  // projection: the camera's orthographic window.
  void set_view() {
    const Grid& g = bound_->grid();
    const double longest = std::max({g.dims[0], g.dims[1], g.dims[2]});
    vpSeti(vpc_, VP_CONCAT_MODE, VP_CONCAT_LEFT);
    vpCurrentMatrix(vpc_, VP_MODEL);
    vpIdentityMatrix(vpc_);
    vpScale(vpc_, longest * g.spacing.x(), longest * g.spacing.y(), longest * g.spacing.z());
    vpCurrentMatrix(vpc_, VP_VIEW);
    vpMatrix4 m;
    std::memset(m, 0, sizeof(m));
    const Eigen::Vector3d r = camera_->right(), u = camera_->up(), d = camera_->view_dir();
    for (int i = 0; i < 3; ++i) {
      m[0][i] = r[i];
      m[1][i] = u[i];
      m[2][i] = d[i];  // mirrored z: VolPack's depth order (TOOLCHAIN.md)
    }
    m[3][3] = 1;
    vpSetMatrix(vpc_, m);
    vpCurrentMatrix(vpc_, VP_PROJECT);
    vpIdentityMatrix(vpc_);
    const double half_w = 0.5 * camera_->width() * camera_->pixel_size();
    const double half_h = 0.5 * camera_->height() * camera_->pixel_size();
    const double depth = 2 * g.bounding_radius() + 1;
    vpWindow(vpc_, VP_PARALLEL, -half_w, half_w, -half_h, half_h, -depth, depth);
  }

  std::unique_ptr<BoundScene> bound_;
  const ObjectStyle* style_ = nullptr;
  std::optional<Camera> camera_;
  std::vector<VolPackVoxel> voxels_;
  std::vector<unsigned char> image_;
  float density_table_[256] = {};
  float member_table_[2] = {};
  float shade_table_[VP_NORM_MAX + 1][3] = {};
  Eigen::Vector3d colour_{1, 1, 1};
  double lo_ = 0, span_ = 1;
  double max_ray_opacity_ = 1, min_voxel_opacity_ = 0;  // as the context holds them
  std::size_t classified_bytes_ = 0;                      // the run-length encodings (model_bytes)
  static std::size_t heap_in_use() {
    const struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;
  }
  vpContext* vpc_ = nullptr;
};

std::string description() {
  std::ostringstream d;
  d << "VolPack 1.0b3 shear-warp (Lacroute), pre-classified, single-threaded; early ray termination at opacity "
    << kTerminationOpacity << " (VP_MAX_RAY_OPACITY, as shearwarp-ert), drops only fully transparent voxels "
    << "(VP_MIN_VOXEL_OPACITY " << kMinVoxelOpacity << ", as the shear-warp); single-object DVR scenes only";
  return d.str();
}

}  // namespace

FCV_REGISTER_VARIANT(twolevel_volpack, "twolevel", "volpack", description(), true,
                     [] { return std::make_unique<VolPackPeer>(); });

}  // namespace fcv::shearwarp

#endif  // FCV_HAVE_VOLPACK
