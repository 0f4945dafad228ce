// Variant "density-bins" of technique "parcoords" (render mode, `density` blend only): the
// aggregated density frame whose drawing cost stops growing with the rows (issue 15). Per gap,
// a 2D histogram over (pixel row at the left axis, pixel row at the right axis) of the rows'
// segments, DOI-weighted: bin (i, j) sums W0 = sum opacity(d)(1 - d) and W1 = sum opacity(d) d,
// so its premultiplied colour is W0 context + W1 focus and its alpha W0 + W1 (the same linear
// mix as parcoords_scene.h line_rgba), and the weighted sums of its segments' end heights.
// Each non-empty bin is drawn once, as one float scanline line (core/draw2d.h) between the
// weighted mean end heights of its segments (the bin's first moment: ends move by at most half
// a bin, and by much less on average than to the bin centres), summed and tone mapped as the
// reference's density. Bins: "density_bins" per image height (default: one per pixel row). A segment with an end outside the image height
// is drawn on its own (counted in unbinned_segments).
// Threads: histograms one gap per task, then tiles (frame_tiles.h) draw every bin of their gap
// clipped to their columns; each pixel's sum runs in bin order: same image for any threads.
#include "accelerated/parcoords/frame_tiles.h"
#include "core/draw2d.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"

#include <cmath>
#include <memory>

namespace fcv::parcoords {

namespace {

constexpr int kTileColumns = 64;

struct Bin {
  float y_left, y_right;  // weighted mean end heights of the bin's segments (a segment's own ends, unbinned)
  float w0, w1;           // context and focus weights
};

class ParcoordsDensityBins : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    if (s_.style.blend != Blend::Density)
      throw InputError(scene.file.string() + ": blend: the density-bins variant draws only \"blend\": \"density\" scenes");
    doi_ = scene_doi(s_, threads_);
    rows_.resize(doi_.size());
    for (std::size_t i = 0; i < rows_.size(); ++i) rows_[i] = i;
    bins_ = s_.density_bins > 0 ? s_.density_bins : s_.layout.height;
  }

  RenderOutput render() override {
    const Layout& l = s_.layout;
    const Style& st = s_.style;
    const int gaps = l.gaps();
    std::vector<std::vector<float>> ys(s_.view.axes.size());
    for (std::size_t a = 0; a < ys.size(); ++a) ys[a] = pixel_heights(s_, a, rows_, threads_);
    // 1. per gap, the histogram and its non-empty bins in bin order (then unbinned segments)
    const float bin_height = float(l.height) / float(bins_);
    std::vector<std::vector<Bin>> drawn(static_cast<std::size_t>(gaps));
    std::vector<double> skipped(std::size_t(gaps), 0), unbinned(std::size_t(gaps), 0);
    parallel_for(0, std::size_t(gaps), threads_, [&](std::size_t g) {
      std::vector<float> w0(std::size_t(bins_) * std::size_t(bins_), 0.0f), w1(w0.size(), 0.0f), sl(w0.size(), 0.0f), sr(w0.size(), 0.0f);
      std::vector<Bin>& out = drawn[g];
      std::vector<Bin> loose;
      const auto& yl = ys[g];
      const auto& yr = ys[g + 1];
      for (std::size_t r = 0; r < rows_.size(); ++r) {
        if (std::isnan(yl[r]) || std::isnan(yr[r])) {
          ++skipped[g];
          continue;
        }
        const double d = doi_[r], a = st.opacity(d);
        const float c0 = float(a * (1 - d)), c1 = float(a * d);
        const float bl = std::floor(yl[r] / bin_height), br = std::floor(yr[r] / bin_height);
        if (!(bl >= 0 && bl < float(bins_) && br >= 0 && br < float(bins_))) {
          loose.push_back({yl[r], yr[r], c0, c1});
          continue;
        }
        const std::size_t i = std::size_t(bl) * std::size_t(bins_) + std::size_t(br);
        w0[i] += c0;
        w1[i] += c1;
        sl[i] += (c0 + c1) * yl[r];
        sr[i] += (c0 + c1) * yr[r];
      }
      for (std::size_t i = 0; i < w0.size(); ++i) {
        const float wsum = w0[i] + w1[i];
        if (wsum > 0) out.push_back({sl[i] / wsum, sr[i] / wsum, w0[i], w1[i]});
      }
      unbinned[g] = double(loose.size());
      out.insert(out.end(), loose.begin(), loose.end());
    });
    // 2. tiles draw their gap's bins
    const auto tiles = frame_tiles(l, kTileColumns);
    std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 2, 0.0f);  // W0, W1 per pixel
    std::vector<double> touched(tiles.size(), 0);
    const float w = float(st.line_width);
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
      const Tile& tile = tiles[t];
      const float x0 = float(l.axis_x[std::size_t(tile.gap)]), x1 = float(l.axis_x[std::size_t(tile.gap) + 1]);
      std::size_t n = 0;
      for (const Bin& b : drawn[std::size_t(tile.gap)])
        draw2d::scanline_line_coverage(x0, b.y_left, x1, b.y_right, w, tile.x0, tile.x1, l.width, l.height, [&](int px, int py, float cov) {
          float* p = &acc[(std::size_t(py) * std::size_t(l.width) + std::size_t(px)) * 2];
          p[0] += cov * b.w0;
          p[1] += cov * b.w1;
          ++n;
        });
      touched[t] = double(n);
    });
    RenderOutput out;
    out.image = Image(l.width, l.height);
    for (std::size_t i = 0; i < std::size_t(l.width) * std::size_t(l.height); ++i) {
      const double a0 = acc[2 * i], a1 = acc[2 * i + 1];
      std::array<double, 3> rgb{};
      for (int k = 0; k < 3; ++k) rgb[std::size_t(k)] = a0 * st.context_color[std::size_t(k)] + a1 * st.focus_color[std::size_t(k)];
      const auto v = density_tone_map(st, rgb[0], rgb[1], rgb[2], a0 + a1);
      for (int k = 0; k < 4; ++k) out.image.pixels[4 * i + std::size_t(k)] = float(v[std::size_t(k)]);
    }
    finish_frame(s_, out.image);
    out.rows = doi_;
    double bins = 0, sk = 0, tp = 0, ub = 0;
    for (int g = 0; g < gaps; ++g) bins += double(drawn[std::size_t(g)].size()), sk += skipped[std::size_t(g)], ub += unbinned[std::size_t(g)];
    for (double t : touched) tp += t;
    out.counters["segments_drawn"] = double(rows_.size()) * gaps - sk;
    out.counters["bins_drawn"] = bins - ub;
    out.counters["unbinned_segments"] = ub;
    out.counters["pixels_touched"] = tp;
    out.counters["gap_rasterizations"] = gaps;
    out.counters["nan_segments_skipped"] = sk;
    return out;
  }

  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  int threads_ = 0;
  int bins_ = 0;
  ParcoordsScene s_;
  std::vector<double> doi_;
  std::vector<std::size_t> rows_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_density_bins, "parcoords", "density-bins",
                               "density blend from per-gap 2D histograms of the pixel rows a segment joins, drawn bin by bin (cost flat in rows)",
                               false, std::vector<std::string>{"render"}, [] { return std::make_unique<ParcoordsDensityBins>(); });

}  // namespace fcv::parcoords
