// Variant "scanline" of technique "parcoords" (render mode): the reference's frame (drawing
// order, colours, over or density blend, parcoords_scene.h) with each segment rasterized by the
// float scanline of core/draw2d.h (one-pixel linear falloff of the perpendicular distance)
// instead of exact coverage, accumulated in float. Threaded by tiles (frame_tiles.h: 64-column
// chunks of a gap; each tile draws every row's segment clipped to its columns, in the same
// order, frame_tiles.h scanline_tile), so the image is the same for any thread count.
#include "accelerated/parcoords/frame_tiles.h"
#include "core/parallel.h"
#include "core/registry.h"

#include <memory>

namespace fcv::parcoords {

namespace {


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
    rgba_ = ordered_rgba(s_.style, doi_, order_);
  }

  RenderOutput render() override {
    const Layout& l = s_.layout;
    std::vector<std::vector<float>> ys(s_.view.axes.size());
    for (std::size_t a = 0; a < ys.size(); ++a) ys[a] = pixel_heights(s_, a, order_, threads_);
    const auto tiles = frame_tiles(l, kTileColumns);
    std::vector<float> acc(std::size_t(l.width) * std::size_t(l.height) * 4, 0.0f);
    std::vector<TileWork> work(tiles.size());
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) { work[t] = scanline_tile(s_, tiles[t], ys, rgba_, acc); });
    RenderOutput out;
    out.image = scanline_image(s_, acc);
    out.rows = doi_;
    double d = 0, tp = 0, sk = 0;
    for (std::size_t t = 0; t < tiles.size(); ++t) tp += work[t].touched;
    // segments and skipped NaN segments once per gap (a gap's tiles see the same rows)
    for (std::size_t t = 0; t < tiles.size(); ++t)
      if (t == 0 || tiles[t].gap != tiles[t - 1].gap) d += work[t].drawn, sk += work[t].skipped;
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
