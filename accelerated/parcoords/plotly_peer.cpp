// Peer "plotly" of technique parcoords (render mode, over blending): plotly.js's WebGL
// parcoords trace (plotly.js-dist-min) in Debian's chromium, headless on SwiftShader, driven by
// puppeteer-core from node: peers/plotly/render.js, installed by `npm ci` in peers/plotly
// (scripts/install-deps.sh). This variant writes the table and layout to temporary files,
// starts `node peers/plotly/render.js` once (prepare: the browser, the page, the first frames,
// where SwiftShader compiles plotly's shaders, untimed) and asks it for one frame per render()
// over render.js's line protocol (bench/runner/peer_process.h's framing).
//
// Configured as a plotly user would for speed: plotly's own WebGL parcoords, staticPlot, no
// mode bar, no text; a frame is plotly's brushing redraw (every line layer redrawn through the
// layers' own render(), what a constraint-range drag calls per mouse move), ending when all
// its animation frames have run (it draws 5000 lines a frame) and the GPU has finished.
//
// What plotly is given and what differs from fcv's reference (docs/techniques/parcoords.md "Peers"):
//  - the values are fcv's normalized axis coordinates (mapping, flip, scale, pan applied by
//    fcv; every dimension's range [0, 1]), rows in fcv's drawing order;
//  - colour and opacity model: plotly has two kinds of line. Rows with DOI < 0.5 (by one more
//    dimension holding the DOI, constraintrange [0.5, 1], its axis just past the frame's right
//    edge: plotly ignores a hidden dimension's constraint) are its "unselected" lines:
//    the context colour at the context opacity, alpha-blended in row order (the same as fcv's
//    DOI-0 lines). Rows with DOI >= 0.5 are its selected lines: opaque (no opacity setting),
//    coloured by the DOI on a two-stop context -> focus colour scale, depth-sorted rather than
//    blended. A scene without brushes (every DOI 0) is therefore drawn exactly as fcv's model
//    says; smooth DOIs between 0 and 1 are not;
//  - lines: 1 px aliased WebGL lines (plotly's line width is the device pixel ratio; the
//    scene's line_width is not used), 8-bit canvas, composited by the browser;
//  - layout: margins set so that plotly's first and last axes sit at fcv's axis_x and its
//    line area (2 px vertical padding inside the plot) spans fcv's axis heights; plotly
//    spaces the axes evenly in floating point, fcv rounds each to a pixel boundary;
//  - axes: plotly's SVG axis lines restyled to the scene's axis colour, 1 px (crisp edges);
//    titles, tick labels, ticks, range texts and brush bars hidden (axis_width 0: axes hidden);
//  - rows with a NaN cell are left out whole (`rows_left_out`);
//  - threads: no setting (chromium and SwiftShader pick their own); results do not depend on --threads.
// Measured (docs/techniques/parcoords.md "Peers"): cars at 1024x768 ~0.75 s a frame, 10^5 rows x
// 12 axes ~6 minutes a frame on 2 busy cores (SwiftShader runs plotly's 64-dimension vertex shader
// for every line of every gap and layer).
// Gives up (InputError, the record fails with the message): density blending; more than 59
// axes (plotly's limit of 60 dimensions, one is the DOI); more than kPlotlyMaxRows rows (plotly keeps
// 68 numbers a vertex in JS arrays for each of its 3 line layers: past it the page runs out of
// heap); a missing node, chromium or peers/plotly/node_modules is a runtime error naming the
// install step.
#include "bench/runner/peer_process.h"
#include "core/error.h"
#include "core/files.h"
#include "core/image.h"
#include "core/registry.h"
#include "reference/parcoords/parcoords_scene.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>

namespace fcv::parcoords {
namespace {

constexpr std::size_t kPlotlyMaxRows = 300'000;
constexpr std::size_t kPlotlyMaxAxes = 59;

std::filesystem::path plotly_dir() { return fcv_root() / "peers" / "plotly"; }
std::string chromium_path() {
  const char* c = std::getenv("FCV_CHROMIUM");
  return c && *c ? c : "/usr/bin/chromium";
}

void write_floats(const std::filesystem::path& p, const std::vector<float>& v) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
  if (!f) throw std::runtime_error("plotly peer: cannot write " + p.string());
}

class PlotlyPeer : public Variant {
 public:
  ~PlotlyPeer() override {
    child_.reset();
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    const std::string file = scene.file.string();
    s_ = load_parcoords_scene(scene, settings.threads);
    const Layout& l = s_.layout;
    const Style& st = s_.style;
    const std::size_t axes = s_.view.axes.size(), rows = s_.table->rows();
    if (st.blend != Blend::Over)
      fail_input(file + ": blend", "the plotly peer draws over blending only (plotly parcoords has no additive \"density\" blend)");
    if (axes < 2 || axes > kPlotlyMaxAxes)
      fail_input(file + ": axes", "the plotly peer draws 2 to " + std::to_string(kPlotlyMaxAxes) +
                                      " axes (plotly parcoords' 60 dimensions, one holds the DOI), the scene has " + std::to_string(axes));
    if (rows > kPlotlyMaxRows)
      fail_input(file + ": dataset", "the plotly peer gives up above " + std::to_string(kPlotlyMaxRows) +
                                         " rows (plotly's per-vertex arrays outgrow the page's heap), the table has " + std::to_string(rows));
    const auto script = plotly_dir() / "render.js";
    if (!std::filesystem::exists(plotly_dir() / "node_modules" / "puppeteer-core") ||
        !std::filesystem::exists(plotly_dir() / "node_modules" / "plotly.js-dist-min"))
      throw PeerUnavailable("the plotly peer needs its node modules: run `npm ci` in " + plotly_dir().string() +
                               " (scripts/install-deps.sh does, unless FCV_BROWSER_PEER=0)");
    if (!std::filesystem::exists(chromium_path()))
      throw PeerUnavailable("the plotly peer needs chromium at " + chromium_path() +
                               " (apt-get install chromium; scripts/install-deps.sh does, unless FCV_BROWSER_PEER=0)");

    doi_ = scene_doi(s_, settings.threads);
    const std::vector<std::size_t> kept = rows_with_every_cell(s_, drawing_order(doi_));
    rows_left_out_ = double(rows - kept.size());
    if (kept.empty()) fail_input(file + ": dataset", "every row has a missing cell: the plotly peer has nothing to draw");
    std::vector<float> values(kept.size() * axes), doi(kept.size());
    for (std::size_t a = 0; a < axes; ++a)
      for (std::size_t k = 0; k < kept.size(); ++k) values[a * kept.size() + k] = float(s_.y(a, kept[k]));
    for (std::size_t k = 0; k < kept.size(); ++k) doi[k] = float(doi_[kept[k]]);

    std::mt19937_64 rng(std::random_device{}() ^ std::uint64_t(::getpid()));
    dir_ = std::filesystem::temp_directory_path() / ("fcv-plotly-" + std::to_string(::getpid()) + "-" + std::to_string(rng() % 1000000000ULL));
    std::filesystem::create_directories(dir_);
    write_floats(dir_ / "values.f32", values);
    write_floats(dir_ / "doi.f32", doi);
    const double top = l.pixel_y(1.0), bottom = l.pixel_y(0.0);
    constexpr double kPlotlyVerticalPadding = 2;  // plotly parcoords' constants.verticalPadding
    nlohmann::json spec = {
        {"width", l.width},
        {"height", l.height},
        {"margin", {{"l", l.axis_x.front()}, {"r", l.width - l.axis_x.back()}, {"t", top - kPlotlyVerticalPadding},
                    {"b", double(l.height) - bottom - kPlotlyVerticalPadding}}},
        {"rows", kept.size()},
        {"dims", axes},
        {"values", "values.f32"},
        {"doi", "doi.f32"},
        {"focus_threshold", 0.5},
        {"context_color", st.context_color},
        {"focus_color", st.focus_color},
        {"context_opacity", st.context_opacity},
        {"background", st.background},
        {"axes", st.axis_width > 0},
        {"axis_color", st.axis_color}};
    write_text_atomically(dir_ / "spec.json", spec.dump());
    frame_file_ = (dir_ / "frame.png").string();
    model_bytes_ = (values.size() + doi.size()) * sizeof(float);
    child_ = std::make_unique<PeerProcess>(std::vector<std::string>{"node", script.string()});
    child_->send("load " + (dir_ / "spec.json").string());
    child_->expect("ready");
  }

  RenderOutput render() override {
    child_->send(have_image_ ? "frame -" : "frame " + frame_file_);
    const std::string answer = child_->expect("frame");
    RenderOutput out;
    const auto space = answer.find(' ');
    if (space != std::string::npos) {
      const auto counters = nlohmann::json::parse(answer.substr(space + 1), nullptr, false);
      if (counters.is_object() && counters.contains("page_ms") && counters["page_ms"].is_number())
        out.counters["page_ms"] = counters["page_ms"].get<double>();
    }
    if (!have_image_) {  // the first frame's pixels, returned for every frame (as OutOfProcessVariant)
      image_ = read_image(frame_file_);
      for (std::size_t i = 3; i < image_.pixels.size(); i += 4) image_.pixels[i] = 1.0f;
      have_image_ = true;
    }
    out.image = image_;
    out.rows = doi_;
    out.counters["rows"] = double(s_.table->rows());
    out.counters["rows_left_out"] = rows_left_out_;
    out.counters["segments_drawn"] = (double(s_.table->rows()) - rows_left_out_) * double(s_.view.axes.size() - 1);
    return out;
  }

  std::size_t model_bytes() const override { return model_bytes_; }

 private:
  ParcoordsScene s_;
  std::vector<double> doi_;
  double rows_left_out_ = 0;
  std::filesystem::path dir_;
  std::string frame_file_;
  std::unique_ptr<PeerProcess> child_;
  std::size_t model_bytes_ = 0;
  Image image_;
  bool have_image_ = false;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_plotly, "parcoords", "plotly",
                               "peer: plotly.js WebGL parcoords in headless chromium (SwiftShader) via puppeteer-core, over blending", true,
                               std::vector<std::string>{"render"}, [] { return std::make_unique<PlotlyPeer>(); });

}  // namespace fcv::parcoords
