// Variant "scanline" of technique "parcoords" (render mode): the reference's frame (drawing
// order, colours, over or density blend, parcoords_scene.h) with each segment rasterized by the
// float scanline of core/draw2d.h (one-pixel linear falloff of the perpendicular distance)
// instead of exact coverage, accumulated in float. Threaded by tiles (frame_tiles.h: 64-column
// chunks of a gap; each tile draws every row's segment clipped to its columns, in the same
// order), so the image is the same for any thread count.
#include "accelerated/parcoords/frame_tiles.h"
#include "core/draw2d.h"
#include "core/parallel.h"
#include "core/registry.h"

#include <cmath>
#include <memory>

namespace fcv::parcoords {

namespace {

constexpr int kTileColumns = 64;

class ParcoordsScanline : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    doi_ = scene_doi(s_, threads_);
    // `over` needs the drawing order; `density` is order-free and runs in row order.
    if (s_.style.blend == Blend::Over) {
      order_ = drawing_order(doi_);
    } else {
      order_.resize(doi_.size());
      for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    }
    rgba_.resize(order_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) {
      const auto c = line_rgba(s_.style, doi_[order_[k]]);
      rgba_[k] = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
    }
  }

  RenderOutput render() override {
    const Layout& l = s_.layout;
    const bool over = s_.style.blend == Blend::Over;
    const float w = float(s_.style.line_width);
    std::vector<std::vector<float>> ys(s_.view.axes.size());
    for (std::size_t a = 0; a < ys.size(); ++a) ys[a] = pixel_heights(s_, a, order_, threads_);
    const auto tiles = frame_tiles(l, kTileColumns);
    std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 4, 0.0f);
    std::vector<double> drawn(tiles.size(), 0), touched(tiles.size(), 0), skipped(tiles.size(), 0);
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
      const Tile& tile = tiles[t];
      const std::vector<float>& yl = ys[std::size_t(tile.gap)];
      const std::vector<float>& yr = ys[std::size_t(tile.gap) + 1];
      const float x0 = float(l.axis_x[std::size_t(tile.gap)]), x1 = float(l.axis_x[std::size_t(tile.gap) + 1]);
      std::size_t n_touched = 0;
      for (std::size_t k = 0; k < order_.size(); ++k) {
        if (std::isnan(yl[k]) || std::isnan(yr[k])) {
          ++skipped[t];
          continue;
        }
        const auto& c = rgba_[k];
        ++drawn[t];
        draw2d::scanline_line_coverage(x0, yl[k], x1, yr[k], w, tile.x0, tile.x1, l.width, l.height, [&](int px, int py, float cov) {
          float* p = &acc[(std::size_t(py) * std::size_t(l.width) + std::size_t(px)) * 4];
          const float keep = over ? 1.0f - cov * c[3] : 1.0f;
          for (int i = 0; i < 4; ++i) p[i] = cov * c[std::size_t(i)] + keep * p[i];
          ++n_touched;
        });
      }
      touched[t] = double(n_touched);
    });
    RenderOutput out;
    out.image = Image(l.width, l.height);
    for (std::size_t i = 0; i < acc.size(); i += 4) {
      if (over) {
        for (int k = 0; k < 4; ++k) out.image.pixels[i + std::size_t(k)] = acc[i + std::size_t(k)];
      } else {
        const auto v = density_tone_map(s_.style, acc[i], acc[i + 1], acc[i + 2], acc[i + 3]);
        for (int k = 0; k < 4; ++k) out.image.pixels[i + std::size_t(k)] = float(v[std::size_t(k)]);
      }
    }
    finish_frame(s_, out.image);
    out.rows = doi_;
    double d = 0, tp = 0, sk = 0;
    for (std::size_t t = 0; t < tiles.size(); ++t) tp += touched[t];
    // segments and skipped NaN segments once per gap (a gap's tiles see the same rows)
    for (std::size_t t = 0; t < tiles.size(); ++t)
      if (t == 0 || tiles[t].gap != tiles[t - 1].gap) d += drawn[t], sk += skipped[t];
    out.counters["segments_drawn"] = d;
    out.counters["pixels_touched"] = tp;
    out.counters["gap_rasterizations"] = l.gaps();
    out.counters["nan_segments_skipped"] = sk;
    return out;
  }

  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  int threads_ = 0;
  ParcoordsScene s_;
  std::vector<double> doi_;
  std::vector<std::size_t> order_;
  std::vector<std::array<float, 4>> rgba_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_scanline, "parcoords", "scanline",
                               "float scanline lines with a one-pixel falloff, threaded by 64-column tiles; over or density blend", false,
                               std::vector<std::string>{"render"}, [] { return std::make_unique<ParcoordsScanline>(); });

}  // namespace fcv::parcoords
