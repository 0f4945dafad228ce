// Peers of the two-level technique: VTK 9.1's volume ray casters on the same data, transfer
// function, camera and image size, for scenes with one visible object in dvr or mip mode.
//   vtk-fixedpoint  vtkFixedPointVolumeRayCastMapper (CPU), 1 thread (with more it leaves a
//                   shading seam along the middle slice, so its images would depend on --threads)
//   vtk-gpu         vtkGPUVolumeRayCastMapper (OpenGL; Mesa's llvmpipe without a GPU)
// VTK needs an X display. Without $DISPLAY the variant runs itself in a child `fcv peer-render`
// under xvfb-run (bench/runner/peer_process.h). What differs from fcv's reference (sampling,
// shading, label masking) is in bench/README.md, "What differs in the VTK peers".
#include "bench/runner/peer_process.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/gradient.h"
#include "core/registry.h"
#include "datasets/registry.h"
#include "reference/twolevel/twolevel_scene.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkFixedPointVolumeRayCastMapper.h>
#include <vtkFloatArray.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv {
namespace {

enum class VtkMapperKind { FixedPoint, Gpu };

// The one visible object of a scene, and how VTK is to render it.
struct PeerObject {
  const ObjectStyle* style = nullptr;
  bool mip = false;
};

PeerObject single_visible_object(const TwoLevelScene& scene, const std::string& file) {
  PeerObject o;
  int visible = 0;
  for (std::size_t i = 0; i < scene.object_count; ++i) {
    const ObjectStyle& s = scene.styles[i];
    if (!s.visible || s.opacity <= 0) continue;
    ++visible;
    o.style = &s;
  }
  if (visible != 1)
    fail_input(file + ": objects", "the VTK peers render scenes with exactly one visible object, this one has " +
                                       std::to_string(visible));
  if (o.style->mode != LocalMode::Dvr && o.style->mode != LocalMode::Mip)
    fail_input(file + ": objects", "the VTK peers render dvr or mip objects, not " + std::string(to_string(o.style->mode)));
  if (!o.style->tf) fail_input(file + ": objects", "the VTK peers need the object's transfer function");
  if (!scene.clip_planes.empty()) fail_input(file + ": clip", "the VTK peers do not clip");
  o.mip = o.style->mode == LocalMode::Mip;
  return o;
}

// The volume as VTK image data in the centred frame, voxels of other labels set to `masked`.
vtkSmartPointer<vtkImageData> centred_image(const Volume& v, const LabelVolume& labels, std::uint16_t label, float masked,
                                            bool& any_masked) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(v.grid.dims[0], v.grid.dims[1], v.grid.dims[2]);
  image->SetSpacing(v.grid.spacing.x(), v.grid.spacing.y(), v.grid.spacing.z());
  const Eigen::Vector3d origin = -0.5 * v.grid.extent();
  image->SetOrigin(origin.x(), origin.y(), origin.z());
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfComponents(1);
  values->SetNumberOfTuples(vtkIdType(v.values.size()));
  float* out = values->GetPointer(0);
  any_masked = false;
  const bool has_labels = labels.labels.size() == v.values.size();
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    const bool inside = !has_labels || labels.labels[i] == label;
    out[i] = inside ? v.values[i] : masked;
    any_masked |= !inside;
  }
  values->SetName("values");
  image->GetPointData()->SetScalars(values);
  return image;
}

class VtkPeer : public Variant {
 public:
  explicit VtkPeer(VtkMapperKind kind) : kind_(kind) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    if (!have_display()) {  // VTK cannot open a window here: render in a child under xvfb-run
      child_ = std::make_unique<OutOfProcessVariant>("twolevel", name(), true);
      child_->prepare(scene, settings);
      return;
    }
    const std::string file = scene.file.string();
    if (scene.camera.projection != Projection::Orthographic)
      fail_input(file + ": camera.projection", "the VTK peers render orthographic cameras only");
    TwoLevelScene parsed = parse_twolevel_scene(scene, LocalMode::Dvr);
    data_ = load_dataset_cached(scene.dataset);
    const Volume* volume = data_->volume();
    if (!volume) fail_input(file + ": dataset", "expected a scalar volume (" + scene.dataset.display() + ")");
    LabelVolume labels = scene_labels(scene, *volume);
    const double max_gradient = compute_gradients(*volume, GradientEstimator::CentralDifference, settings.threads).max_magnitude;
    resolve_defaults(parsed, summarize(*volume, labels, max_gradient), file);
    const PeerObject object = single_visible_object(parsed, file);

    // Voxels outside the object get a value below the data and the transfer function, transparent.
    const double lo = volume->range[0], hi = volume->range[1], span = hi > lo ? hi - lo : 1.0;
    const double tf_lo = std::min(lo, object.style->tf->points().front().value);
    const float masked = float(tf_lo - span);
    bool any_masked = false;
    image_ = centred_image(*volume, labels, object.style->label, masked, any_masked);
    build_property(parsed, object, any_masked ? std::optional<double>(tf_lo - 1e-3 * span) : std::nullopt, masked);
    build_pipeline(object, *volume);
    place_camera(scene, volume->grid.bounding_radius());
    width_ = scene.width;
    height_ = scene.height;
  }

  RenderOutput render() override {
    if (child_) return child_->render();
    window_->Render();
    vtkNew<vtkFloatArray> pixels;
    window_->GetRGBAPixelData(0, 0, width_ - 1, height_ - 1, 0, pixels);
    RenderOutput out;
    out.image = Image(width_, height_);
    const float* p = pixels->GetPointer(0);
    for (int y = 0; y < height_; ++y) {  // VTK's rows start at the bottom
      const float* row = p + std::size_t(height_ - 1 - y) * std::size_t(width_) * 4;
      for (int x = 0; x < width_; ++x) out.image.set(x, y, {row[4 * x], row[4 * x + 1], row[4 * x + 2], 1.0f});
    }
    out.counters["rays"] = double(width_) * double(height_);
    return out;
  }

  std::size_t model_bytes() const override {
    if (child_) return child_->model_bytes();
    return image_ ? std::size_t(image_->GetActualMemorySize()) * 1024 : 0;
  }

 private:
  std::string name() const { return kind_ == VtkMapperKind::FixedPoint ? "vtk-fixedpoint" : "vtk-gpu"; }

  void build_property(const TwoLevelScene& scene, const PeerObject& object, std::optional<double> transparent_below,
                      float masked) {
    vtkNew<vtkColorTransferFunction> colour;
    vtkNew<vtkPiecewiseFunction> opacity;
    const double object_opacity = object.style->opacity;
    if (transparent_below) {
      colour->AddRGBPoint(masked, 0, 0, 0);
      opacity->AddPoint(masked, 0);
      opacity->AddPoint(*transparent_below, 0);
    }
    for (const auto& p : object.style->tf->points()) {
      colour->AddRGBPoint(p.value, p.color.x(), p.color.y(), p.color.z());
      opacity->AddPoint(p.value, std::clamp(double(p.opacity) * object_opacity, 0.0, 1.0));
    }
    property_ = vtkSmartPointer<vtkVolumeProperty>::New();
    property_->SetColor(colour);
    property_->SetScalarOpacity(opacity);
    property_->SetInterpolationTypeToLinear();
    // fcv's opacities are per voxel length (the smallest spacing).
    property_->SetScalarOpacityUnitDistance(voxel_length_of(*image_));
    if (!object.mip) {
      property_->ShadeOn();
      property_->SetAmbient(scene.material.ambient);
      property_->SetDiffuse(scene.material.diffuse);
      property_->SetSpecular(scene.material.specular);
      property_->SetSpecularPower(scene.material.shininess);
    }
  }

  static double voxel_length_of(vtkImageData& image) {
    const double* s = image.GetSpacing();
    return std::min({s[0], s[1], s[2]});
  }

  void build_pipeline(const PeerObject& object, const Volume& volume) {
    const double sample = std::min({volume.grid.spacing.x(), volume.grid.spacing.y(), volume.grid.spacing.z()});
    vtkSmartPointer<vtkVolumeMapper> mapper;
    if (kind_ == VtkMapperKind::FixedPoint) {
      auto m = vtkSmartPointer<vtkFixedPointVolumeRayCastMapper>::New();
      m->SetNumberOfThreads(1);
      m->AutoAdjustSampleDistancesOff();
      m->SetSampleDistance(sample);
      m->SetInteractiveSampleDistance(sample);
      mapper = m;
    } else {
      auto m = vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New();
      m->AutoAdjustSampleDistancesOff();
      m->SetSampleDistance(float(sample));
      m->UseJitteringOff();
      mapper = m;
    }
    mapper->SetInputData(image_);
    if (object.mip) mapper->SetBlendModeToMaximumIntensity();
    else mapper->SetBlendModeToComposite();
    volume_actor_ = vtkSmartPointer<vtkVolume>::New();
    volume_actor_->SetMapper(mapper);
    volume_actor_->SetProperty(property_);

    renderer_ = vtkSmartPointer<vtkRenderer>::New();
    renderer_->SetBackground(0, 0, 0);
    renderer_->AddVolume(volume_actor_);
    renderer_->AutomaticLightCreationOff();
    vtkNew<vtkLight> light;  // a headlight like fcv's; white ambient, or the fixed-point mapper's ambient term is lost
    light->SetLightTypeToHeadlight();
    light->SetAmbientColor(1, 1, 1);
    light->SetDiffuseColor(1, 1, 1);
    light->SetSpecularColor(1, 1, 1);
    light->SetIntensity(1);
    renderer_->AddLight(light);
    window_ = vtkSmartPointer<vtkRenderWindow>::New();
    window_->SetOffScreenRendering(1);
    window_->AddRenderer(renderer_);
  }

  void place_camera(const Scene& scene, double bounding_radius) {
    window_->SetSize(scene.width, scene.height);
    const CameraSpec& c = scene.camera;
    const Eigen::Vector3d view = view_direction(c.azimuth_deg, c.elevation_deg).normalized();
    const bool polar = std::abs(std::abs(c.elevation_deg) - 90.0) < 1e-9;
    const double r = std::max(bounding_radius, 1e-12);
    const double distance = c.distance > 0 ? c.distance * r : 4.0 * r;
    vtkCamera* camera = renderer_->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(0, 0, 0);
    camera->SetPosition(-view.x() * distance, -view.y() * distance, -view.z() * distance);
    camera->SetViewUp(0, polar ? 1 : 0, polar ? 0 : 1);
    // Zoom 1 fits the bounding sphere into the shorter side; ParallelScale is half the height.
    const double aspect = double(scene.height) / double(std::min(scene.width, scene.height));
    camera->SetParallelScale(r / c.zoom * aspect);
    camera->SetClippingRange(std::max(1e-3 * r, distance - 2 * r), distance + 2 * r);
  }

  VtkMapperKind kind_;
  std::unique_ptr<OutOfProcessVariant> child_;
  std::shared_ptr<const Dataset> data_;
  vtkSmartPointer<vtkImageData> image_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  vtkSmartPointer<vtkVolume> volume_actor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkRenderWindow> window_;
  int width_ = 0, height_ = 0;
};

}  // namespace

FCV_REGISTER_VARIANT(twolevel_vtk_fixedpoint, "twolevel", "vtk-fixedpoint",
                     "peer: VTK vtkFixedPointVolumeRayCastMapper, 1 thread, one visible dvr/mip object", true,
                     [] { return std::make_unique<VtkPeer>(VtkMapperKind::FixedPoint); });
FCV_REGISTER_VARIANT(twolevel_vtk_gpu, "twolevel", "vtk-gpu",
                     "peer: VTK vtkGPUVolumeRayCastMapper (Mesa llvmpipe without a GPU), one visible dvr/mip object", true,
                     [] { return std::make_unique<VtkPeer>(VtkMapperKind::Gpu); });

}  // namespace fcv
