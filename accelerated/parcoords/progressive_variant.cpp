// Variant "progressive" of technique "parcoords" (render mode): progressive rendering
// (TECHNIQUES.md §4: a fast preview, then the high-quality image), both in one timed frame.
//  - preview: a strided subsample of the rows, every S-th with S = max(1, rows / 8192) (over:
//    of the drawing order), drawn as a cheap frame: density scenes by the aggregated density
//    frame (density_engine.h) with weights x S and 6-pixel bins (at least height / 128),
//    over scenes by the scanline (frame_tiles.h scanline_tile);
//  - final: the quality image: density scenes as the `density-bins` variant, over scenes as the
//    `scanline` variant (bit for bit).
// RenderOutput::image is the final image. Counters: preview_ms (wall time from the start of the
// frame to the finished preview image), preview_rows, preview_psnr_db (the preview against the
// final image, RGB PSNR as core/metrics.h), final_ms (the whole frame). Images do not depend on the thread
// count (those of the engines used).
#include "accelerated/parcoords/density_engine.h"
#include "accelerated/parcoords/frame_tiles.h"
#include "core/metrics.h"
#include "core/parallel.h"
#include "core/registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace fcv::parcoords {

namespace {


// PSNR of b against a over the RGB channels (the frames are opaque), 20 log10(1 / rmse): the
// image kind's primary metric without its SSIM, which would cost more than the preview.
double rgb_psnr(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.pixels.size(); i += 4)
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = double(a.pixels[i + k]) - double(b.pixels[i + k]);
      s += d * d;
    }
  return psnr_from_rmse(std::sqrt(s / double(3 * (a.pixels.size() / 4))));
}
// The preview's budget is time, not error (issue 15: <= 30 ms at 10^6 rows): 8192 rows (measured
// at 10^6 rows x 12 axes: preview_psnr_db 21.0 dB against the final image; 16384 rows: 23.5 dB).
constexpr std::size_t kPreviewRows = 8192;

class ParcoordsProgressive : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    doi_ = scene_doi(s_, threads_);
    step_ = std::max<std::size_t>(1, doi_.size() / kPreviewRows);
    if (s_.style.blend == Blend::Density) {
      rows_ = density_rows(s_.style, doi_);
      bin_px_ = s_.density_bins > 0 ? float(s_.layout.height) / float(s_.density_bins) : 0.0f;
    } else {
      order_ = drawing_order(doi_);
      rgba_ = ordered_rgba(s_.style, doi_, order_);
      for (std::size_t k = 0; k < order_.size(); k += step_) preview_order_.push_back(order_[k]);
      preview_rgba_ = ordered_rgba(s_.style, doi_, preview_order_);
    }
  }

  RenderOutput render() override {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const Layout& l = s_.layout;
    const bool density = s_.style.blend == Blend::Density;
    Image preview;
    double preview_rows = 0;
    if (density) {
      const auto ys = axis_pixel_heights(s_, step_, threads_);
      std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 2, 0.0f);
      const float coarse = std::max(6.0f, float(l.height) / 128.0f);
      preview_rows = double(ys[0].size());
      draw_density(s_, ys, rows_, step_, float(step_), coarse, {}, acc, threads_);
      preview = density_image(s_, acc, threads_);
    } else {
      preview = scanline_frame(preview_order_, preview_rgba_);
      preview_rows = double(preview_order_.size());
    }
    const double preview_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    RenderOutput out;
    if (density) {
      const auto ys = axis_pixel_heights(s_, 1, threads_);
      std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 2, 0.0f);
      const DensityStats d = draw_density(s_, ys, rows_, 1, 1.0f, bin_px_, {}, acc, threads_);
      out.image = density_image(s_, acc, threads_);
      out.counters["bins_drawn"] = d.bins;
      out.counters["segments_drawn"] = d.segments;
      out.counters["nan_segments_skipped"] = d.skipped;
    } else {
      out.image = scanline_frame(order_, rgba_);
    }
    const double final_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    out.rows = doi_;
    out.counters["preview_ms"] = preview_ms;
    out.counters["final_ms"] = final_ms;
    out.counters["preview_rows"] = preview_rows;
    out.counters["preview_psnr_db"] = std::min(rgb_psnr(out.image, preview), 999.0);
    out.counters["gap_rasterizations"] = l.gaps();
    return out;
  }

  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  Image scanline_frame(const std::vector<std::size_t>& order, const std::vector<std::array<float, 4>>& rgba) const {
    const Layout& l = s_.layout;
    std::vector<std::vector<float>> ys(s_.view.axes.size());
    for (std::size_t a = 0; a < ys.size(); ++a) ys[a] = pixel_heights(s_, a, order, threads_);
    const auto tiles = frame_tiles(l, kTileColumns);
    std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 4, 0.0f);
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) { scanline_tile(s_, tiles[t], ys, rgba, acc); });
    return scanline_image(s_, acc);
  }

  int threads_ = 0;
  std::size_t step_ = 1;
  float bin_px_ = 0;
  ParcoordsScene s_;
  std::vector<double> doi_;
  DensityRows rows_;
  std::vector<std::size_t> order_, preview_order_;
  std::vector<std::array<float, 4>> rgba_, preview_rgba_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_progressive, "parcoords", "progressive",
                               "a preview from a row subsample (coarse density bins or scanline), then the quality image (density-bins or scanline); preview_ms, preview_psnr_db",
                               false, std::vector<std::string>{"render"}, [] { return std::make_unique<ParcoordsProgressive>(); });

}  // namespace fcv::parcoords
