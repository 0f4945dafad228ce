// Peer "vtk-chart" of technique parcoords (render mode, over blending): VTK 9.1's
// vtkChartParallelCoordinates in a vtkContextView, rendered off screen (OpenGL; Mesa's llvmpipe
// without a GPU). VTK needs an X display: without $DISPLAY the variant runs itself in a child
// `fcv peer-render` under xvfb-run (bench/runner/peer_process.h), as the volume peers do.
//
// Configured as a VTK user would for speed: no multisampling, no text (axis titles, labels,
// ticks off), one vtkPlotParallelCoordinates drawing every row with one DrawPoly, per-row
// colours from a lookup table (ScalarVisibility), fixed axis ranges (no AutoScale).
//
// What the peer is given and what differs from fcv's reference (docs/techniques/parcoords.md "Peers"):
//  - the table VTK plots is fcv's normalized axis coordinates (mapping, flip, scale and pan
//    applied by fcv; every axis range [0, 1]), rows in fcv's drawing order (context first, then
//    by increasing DOI), one column per axis (duplicated axes allowed);
//  - colour and opacity: each row's line colour from a 256-entry vtkLookupTable over the DOI
//    (fcv's linear context -> focus ramp, DOI quantized to 1/255); the opacity is one for all
//    rows, the context opacity (VTK 9.1's plot uses only the RGB of the mapped colours, the
//    alpha is its pen's), so rows with DOI > 0 are as transparent as context rows; a scene
//    without brushes (every DOI 0) gets fcv's colours and opacity exactly; 8-bit framebuffer;
//  - lines: VTK's 2D OpenGL device, pen width = line_width; polylines with joins at the axes
//    (fcv clips each segment to its gap with butt caps), GL rasterization instead of coverage;
//  - rows with a NaN cell are left out whole (fcv skips only the segments that touch it);
//    counted as `rows_left_out`;
//  - layout: vtkChartParallelCoordinates places its axes itself, on every paint (borders 60,
//    50, 60, 20 px; axis i at 60 + i * floor(span / (n - 1))). The window is made larger by the
//    border difference, so that the first axis and the axis heights match fcv's Layout, and the
//    image is cropped to fcv's frame (rows above the window: background). Where fcv's span
//    (W - 2 padding) is not a multiple of n - 1, VTK's axis i sits up to i px left of fcv's
//    (fcv rounds each axis to its pixel boundary): the peer scenes (scenes/parcoords/peer_*.json)
//    pick a padding that makes the step whole;
//  - axes: vtkAxis lines in the scene's axis colour and width (1 px GL lines), under nothing:
//    the chart paints them after the lines, as fcv does.
//  - threads: VTK's chart draws on one thread; the GL rasterizer is llvmpipe, whose thread
//    count (LP_NUM_THREADS) the child sets from --threads before it opens its window.
// Gives up (InputError, the record fails with the message): density blending (vtkContext2D has
// no additive blend), more than kVtkMaxRows rows (each row is one DrawPoly: ~minutes a frame past
// it), fewer than 2 axes, line width 0.
#include "bench/runner/peer_process.h"
#include "core/error.h"
#include "core/registry.h"
#include "reference/parcoords/parcoords_scene.h"

#include <vtkAxis.h>
#include <vtkChartParallelCoordinates.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlotParallelCoordinates.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace fcv::parcoords {
namespace {

constexpr std::size_t kVtkMaxRows = 2'000'000;
// vtkChartParallelCoordinates::UpdateGeometry: SetBorders(left 60, bottom 50, right 60, top 20).
constexpr int kBorderLeft = 60, kBorderBottom = 50, kBorderRight = 60, kBorderTop = 20;

// The table column of axis a ("a0", "a1", ...; axes may show one column twice).
std::string column_name(std::size_t a) {
  std::string s = "a";
  s += std::to_string(a);  // (not "a" + to_string: GCC 12's -Wrestrict false positive)
  return s;
}

unsigned char byte_of(double v) { return static_cast<unsigned char>(std::clamp(std::lround(v * 255.0), 0L, 255L)); }

class VtkChartPeer : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    if (!have_display()) {  // VTK cannot open a window here: render in a child under xvfb-run
      child_ = std::make_unique<OutOfProcessVariant>("parcoords", "vtk-chart", true);
      child_->prepare(scene, settings);
      return;
    }
    const std::string file = scene.file.string();
    s_ = load_parcoords_scene(scene, settings.threads);
    const Layout& l = s_.layout;
    const std::size_t axes = s_.view.axes.size(), rows = s_.table->rows();
    if (s_.style.blend != Blend::Over)
      fail_input(file + ": blend", "the vtk-chart peer draws over blending only (vtkContext2D has no additive blend for \"density\")");
    if (axes < 2) fail_input(file + ": axes", "the vtk-chart peer needs at least 2 axes, the scene has " + std::to_string(axes));
    if (rows > kVtkMaxRows)
      fail_input(file + ": dataset", "the vtk-chart peer gives up above " + std::to_string(kVtkMaxRows) + " rows (one DrawPoly per row), the table has " +
                                         std::to_string(rows));
    if (!(s_.style.line_width > 0)) fail_input(file + ": line_width", "the vtk-chart peer draws lines of width > 0");

    if (std::getenv(kPeerChildEnv) && settings.threads > 0)  // llvmpipe reads it when the GL context is made
      setenv("LP_NUM_THREADS", std::to_string(settings.threads).c_str(), 1);

    // The table: one float column per axis (normalized coordinate), rows in drawing order, NaN rows left out.
    doi_ = scene_doi(s_, settings.threads);
    const std::vector<std::size_t> kept = rows_with_every_cell(s_, drawing_order(doi_));
    rows_left_out_ = double(rows - kept.size());
    if (kept.empty()) fail_input(file + ": dataset", "every row has a missing cell: the vtk-chart peer has nothing to draw");
    table_ = vtkSmartPointer<vtkTable>::New();
    for (std::size_t a = 0; a < axes; ++a) {
      vtkNew<vtkFloatArray> col;
      col->SetName(column_name(a).c_str());
      col->SetNumberOfTuples(vtkIdType(kept.size()));
      for (std::size_t k = 0; k < kept.size(); ++k) col->SetValue(vtkIdType(k), float(s_.y(a, kept[k])));
      table_->AddColumn(col);
    }
    vtkNew<vtkFloatArray> doi;
    doi->SetName("doi");
    doi->SetNumberOfTuples(vtkIdType(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k) doi->SetValue(vtkIdType(k), float(doi_[kept[k]]));
    table_->AddColumn(doi);

    // DOI -> non-premultiplied colour and opacity, fcv's linear ramps.
    vtkNew<vtkLookupTable> lut;
    lut->SetNumberOfTableValues(256);
    lut->SetRange(0.0, 1.0);
    const Style& st = s_.style;
    for (int i = 0; i < 256; ++i) {
      const double d = i / 255.0;
      double c[3];
      for (int k = 0; k < 3; ++k) c[k] = st.context_color[std::size_t(k)] + (st.focus_color[std::size_t(k)] - st.context_color[std::size_t(k)]) * d;
      lut->SetTableValue(i, c[0], c[1], c[2], st.opacity(d));
    }

    // Window: fcv's layout plus the chart's own borders (see the header).
    const int span_x = l.axis_x.back() - l.axis_x.front();
    const double top = l.pixel_y(1.0), bottom = l.pixel_y(0.0);
    win_w_ = span_x + kBorderLeft + kBorderRight;
    win_h_ = int(std::lround(bottom - top)) + kBorderBottom + kBorderTop;
    offset_x_ = kBorderLeft - l.axis_x.front();
    offset_y_ = kBorderTop - int(std::lround(top));

    view_ = vtkSmartPointer<vtkContextView>::New();
    view_->GetRenderer()->SetBackground(st.background[0], st.background[1], st.background[2]);
    view_->GetRenderWindow()->SetOffScreenRendering(1);
    view_->GetRenderWindow()->SetMultiSamples(0);
    view_->GetRenderWindow()->SetSize(win_w_, win_h_);
    chart_ = vtkSmartPointer<vtkChartParallelCoordinates>::New();
    view_->GetScene()->AddItem(chart_);
    auto* plot = vtkPlotParallelCoordinates::SafeDownCast(chart_->GetPlot(0));
    plot->SetInputData(table_);
    chart_->SetColumnVisibilityAll(false);
    for (std::size_t a = 0; a < axes; ++a) chart_->SetColumnVisibility(column_name(a).c_str(), true);
    plot->SetLookupTable(lut);
    plot->SetScalarVisibility(1);
    plot->SelectColorArray("doi");
    plot->GetPen()->SetWidth(float(st.line_width));
    // VTK 9.1's plot takes only the RGB of a row's mapped colour (vtkPen::SetColor(unsigned char[3]));
    // the opacity is the plot pen's, one for every row: the context opacity.
    plot->GetPen()->SetOpacityF(st.context_opacity);
    chart_->Update();
    for (std::size_t a = 0; a < axes; ++a) {
      vtkAxis* axis = chart_->GetAxis(int(a));
      axis->SetBehavior(vtkAxis::FIXED);
      axis->SetRange(0.0, 1.0);
      axis->SetTitle("");
      axis->SetLabelsVisible(false);
      axis->SetRangeLabelsVisible(false);
      axis->SetTicksVisible(false);
      axis->SetGridVisible(false);
      axis->SetAxisVisible(st.axis_width > 0);
      axis->GetPen()->SetColor(byte_of(st.axis_color[0]), byte_of(st.axis_color[1]), byte_of(st.axis_color[2]), 255);
      axis->GetPen()->SetWidth(float(std::max(st.axis_width, 1e-3)));
    }
    view_->GetRenderWindow()->Render();  // untimed: the GL context, shaders, the chart's layout
  }

  RenderOutput render() override {
    if (child_) return child_->render();
    vtkRenderWindow* window = view_->GetRenderWindow();
    window->Render();
    vtkNew<vtkFloatArray> pixels;
    window->GetRGBAPixelData(0, 0, win_w_ - 1, win_h_ - 1, 0, pixels);
    const Layout& l = s_.layout;
    RenderOutput out;
    out.image = Image(l.width, l.height);
    const Style& st = s_.style;
    const float* p = pixels->GetPointer(0);
    for (int y = 0; y < l.height; ++y) {
      const int wy = y + offset_y_;  // window row from the top; VTK's rows start at the bottom
      for (int x = 0; x < l.width; ++x) {
        const int wx = x + offset_x_;
        if (wy < 0 || wy >= win_h_ || wx < 0 || wx >= win_w_) {
          out.image.set(x, y, {float(st.background[0]), float(st.background[1]), float(st.background[2]), 1.0f});
          continue;
        }
        const float* q = p + (std::size_t(win_h_ - 1 - wy) * std::size_t(win_w_) + std::size_t(wx)) * 4;
        out.image.set(x, y, {q[0], q[1], q[2], 1.0f});
      }
    }
    out.rows = doi_;
    out.counters["rows"] = double(s_.table->rows());
    out.counters["rows_left_out"] = rows_left_out_;
    out.counters["segments_drawn"] = (double(s_.table->rows()) - rows_left_out_) * double(s_.view.axes.size() - 1);
    return out;
  }

  std::size_t model_bytes() const override {
    if (child_) return child_->model_bytes();
    return table_ ? std::size_t(table_->GetActualMemorySize()) * 1024 : 0;
  }

 private:
  std::unique_ptr<OutOfProcessVariant> child_;
  ParcoordsScene s_;
  std::vector<double> doi_;
  double rows_left_out_ = 0;
  vtkSmartPointer<vtkTable> table_;
  vtkSmartPointer<vtkContextView> view_;
  vtkSmartPointer<vtkChartParallelCoordinates> chart_;
  int win_w_ = 0, win_h_ = 0, offset_x_ = 0, offset_y_ = 0;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_vtk_chart, "parcoords", "vtk-chart",
                               "peer: VTK vtkChartParallelCoordinates off screen (OpenGL, llvmpipe), over blending, per-row LUT colours", true,
                               std::vector<std::string>{"render"}, [] { return std::make_unique<VtkChartPeer>(); });

}  // namespace fcv::parcoords
