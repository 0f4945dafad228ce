// Peer variant "vtk-gaussian" of technique "rbf": VTK's Gaussian-kernel point interpolation
// (vtkPointInterpolator + vtkGaussianKernel) samples the scene's input points — the data set the
// model was encoded from, not the model — at the same slice or plane fragments as the reference
// (render_frame.h), which are then composited by the same compose_image. Its field error against
// the reference therefore measures how far a direct scattered-data interpolation is from the RBF
// reconstruction. Kernel radius: 2.5 × the mean input point spacing ((box volume / points)^⅓),
// sharpness 2 (VTK's default), the points inside the radius (VTK's default footprint).
// Isosurface normals come from central differences of the interpolated field.
#include "core/registry.h"
#include "datasets/registry.h"
#include "reference/rbf/rbf_scene.h"
#include "reference/rbf/render_frame.h"
#include "reference/rbf/scalar_points.h"

#include <vtkDoubleArray.h>
#include <vtkGaussianKernel.h>
#include <vtkPointData.h>
#include <vtkPointInterpolator.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>

namespace fcv::rbf {

namespace {

class VtkGaussianPeer : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_rbf_scene(scene, threads_);
    const auto data = load_dataset_cached(scene.dataset);
    const JsonFields f = scene.fields();
    const ScalarPoints points = points_from_dataset(*data, f.string("attribute", std::string()));
    source_ = vtkSmartPointer<vtkPolyData>::New();
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetDataTypeToDouble();
    auto values = vtkSmartPointer<vtkDoubleArray>::New();
    values->SetName("value");
    for (std::size_t i = 0; i < points.size(); ++i) {
      pts->InsertNextPoint(points.positions[i].data());
      values->InsertNextValue(points.values[i]);
    }
    source_->SetPoints(pts);
    source_->GetPointData()->SetScalars(values);
    const Eigen::Vector3d extent = (points.bounds[1] - points.bounds[0]).cwiseMax(1e-9);
    spacing_ = std::cbrt(extent.prod() / double(std::max<std::size_t>(points.size(), 1)));
    input_bytes_ = points.size() * 4 * sizeof(float);
  }

  RenderOutput render() override {
    const RenderFrame& frame = *scene_.frame;
    // Every fragment as a probe point, in field order.
    auto probe_points = vtkSmartPointer<vtkPoints>::New();
    probe_points->SetDataTypeToDouble();
    probe_points->SetNumberOfPoints(vtkIdType(frame.fragment_count()));
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x) {
        const RenderFrame::Span& s = frame.span(x, y);
        for (int k = s.begin; k < s.end; ++k)
          probe_points->SetPoint(vtkIdType(frame.field_offset(x, y) + std::size_t(k - s.begin)), frame.fragment(x, y, k).data());
      }
    RenderOutput out;
    out.field = interpolate(probe_points);
    std::size_t hits = 0;
    out.image = compose_image(frame, scene_.rbf, out.field,
                              [&](int, int, const Eigen::Vector3d& p) { return central_difference(p); }, threads_, &hits);
    out.counters["fragments"] = double(frame.fragment_count());
    out.counters["input_points"] = double(source_->GetNumberOfPoints());
    return out;
  }

  std::size_t model_bytes() const override { return input_bytes_; }

 private:
  int threads_ = 0;
  LoadedRbfScene scene_;
  vtkSmartPointer<vtkPolyData> source_;
  double spacing_ = 1;
  std::size_t input_bytes_ = 0;

  std::vector<double> interpolate(vtkPoints* at) const {
    auto probe = vtkSmartPointer<vtkPolyData>::New();
    probe->SetPoints(at);
    auto kernel = vtkSmartPointer<vtkGaussianKernel>::New();
    kernel->SetRadius(2.5 * spacing_);
    kernel->SetSharpness(2.0);
    auto interpolator = vtkSmartPointer<vtkPointInterpolator>::New();
    interpolator->SetInputData(probe);
    interpolator->SetSourceData(source_);
    interpolator->SetKernel(kernel);
    interpolator->SetNullPointsStrategyToClosestPoint();
    interpolator->Update();
    vtkDataArray* result = interpolator->GetOutput()->GetPointData()->GetArray("value");
    std::vector<double> values(std::size_t(at->GetNumberOfPoints()), 0.0);
    if (result)
      for (vtkIdType i = 0; i < at->GetNumberOfPoints(); ++i) values[std::size_t(i)] = result->GetTuple1(i);
    return values;
  }

  Eigen::Vector3d central_difference(const Eigen::Vector3d& p) const {
    auto pts = vtkSmartPointer<vtkPoints>::New();
    pts->SetDataTypeToDouble();
    const double h = 0.5 * spacing_;
    for (int a = 0; a < 3; ++a)
      for (double sign : {1.0, -1.0}) {
        Eigen::Vector3d q = p;
        q[a] += sign * h;
        pts->InsertNextPoint(q.data());
      }
    const std::vector<double> v = interpolate(pts);
    return {(v[0] - v[1]) / (2 * h), (v[2] - v[3]) / (2 * h), (v[4] - v[5]) / (2 * h)};
  }
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(rbf_vtk_gaussian, "rbf", "vtk-gaussian",
                     "VTK vtkPointInterpolator + vtkGaussianKernel: the input points sampled at the reference's fragments",
                     true, kRbfRenderModes, [] { return std::make_unique<VtkGaussianPeer>(); });

}  // namespace fcv::rbf
