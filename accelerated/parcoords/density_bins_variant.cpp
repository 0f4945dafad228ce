// Variant "density-bins" of technique "parcoords" (render mode, `density` blend only): the
// aggregated density frame whose drawing cost stops growing with the rows (issue 15), by
// density_engine.h: per gap a DOI-weighted 2D histogram of the segments' (left, right) pixel
// heights, each non-empty bin drawn once as a line between its segments' weighted mean end
// heights, column by column into an L1-resident column accumulator (a box of the line's exact
// area per column deposited as four steps into a difference array, one prefix sum per column).
// Bins: "density_bins" per image height when set; by default 1 pixel up to 1e5 segments per
// gap, then sqrt(segments / 1e5) pixels (density_engine.h auto_bin_px). A segment with an end
// outside the image height is drawn on its own (counted in unbinned_segments).
// Timed frame: the rows' pixel heights, the histograms and the drawing (the DOI column and the
// per-row weights are the scene's state, computed in prepare()).
// Threads: histograms one gap per task, then 64-column tiles; each pixel's sum runs in bin
// order: the same image for any thread count.
#include "accelerated/parcoords/density_engine.h"
#include "core/error.h"
#include "core/registry.h"

#include <memory>

namespace fcv::parcoords {

namespace {

class ParcoordsDensityBins : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    if (s_.style.blend != Blend::Density)
      throw InputError(scene.file.string() + ": blend: the density-bins variant draws only \"blend\": \"density\" scenes");
    doi_ = scene_doi(s_, threads_);
    rows_ = density_rows(s_.style, doi_);
    bin_px_ = s_.density_bins > 0 ? float(s_.layout.height) / float(s_.density_bins) : 0.0f;
  }

  RenderOutput render() override {
    const Layout& l = s_.layout;
    const auto ys = axis_pixel_heights(s_, 1, threads_);
    std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 2, 0.0f);
    const DensityStats d = draw_density(s_, ys, rows_, 1, 1.0f, bin_px_, {}, acc, threads_);
    RenderOutput out;
    out.image = density_image(s_, acc, threads_);
    out.rows = doi_;
    out.counters["segments_drawn"] = d.segments;
    out.counters["bins_drawn"] = d.bins;
    out.counters["unbinned_segments"] = d.unbinned;
    out.counters["bin_columns"] = d.bin_columns;
    out.counters["bin_px"] = bin_px_ > 0 ? bin_px_ : auto_bin_px(double(s_.table->rows()));
    out.counters["gap_rasterizations"] = d.gaps;
    out.counters["nan_segments_skipped"] = d.skipped;
    return out;
  }

  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  int threads_ = 0;
  float bin_px_ = 0;
  ParcoordsScene s_;
  std::vector<double> doi_;
  DensityRows rows_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_density_bins, "parcoords", "density-bins",
                               "density blend from per-gap 2D histograms of the pixel rows a segment joins, drawn column by column (cost flat in rows)",
                               false, std::vector<std::string>{"render"}, [] { return std::make_unique<ParcoordsDensityBins>(); });

}  // namespace fcv::parcoords
