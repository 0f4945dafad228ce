// Variant "incremental" of technique "parcoords" (render mode): re-render only what an
// interaction changed (TECHNIQUES.md §4: flipping an axis redraws its two neighbouring gaps).
// Design:
//  - the interaction: the axis k the scene shows flipped (the first axis with "flip": true;
//    when none is, the middle axis, n/2) was flipped by the user; the frame before it is the
//    scene's state with axis k's flip toggled;
//  - prepare() (untimed, the frames before the interaction) draws that previous state in full
//    with the scanline rasterization (frame_tiles.h scanline_tile, the `scanline` variant's
//    frame) and caches its per-gap layers (the accumulator: gaps own disjoint pixel columns, so
//    a gap's layer is its columns) and its DOI column;
//  - render() (timed) computes the DOI column of the scene's state; when it equals the cached
//    one (no angular brush on a gap of axis k), it starts from a copy of the cached layers and
//    redraws only the gaps k - 1 and k (one at the first or last axis) in the scene's state;
//    when the flip changed a DOI, every gap's colours or order may have changed and it redraws
//    every gap. Then the axes and the background (finish_frame).
// render() never changes the cache, so it is repeatable, and its image is the scene's state:
// bit for bit the `scanline` variant's image of the same scene (same rows, order, colours and
// per-pixel order). Counters: gap_rasterizations (gaps redrawn; full_frame_gaps for a full frame),
// flipped_axis, segments_drawn, pixels_touched of the redrawn gaps.
#include "accelerated/parcoords/frame_tiles.h"
#include "core/parallel.h"
#include "core/registry.h"

#include <memory>

namespace fcv::parcoords {

namespace {


std::vector<std::size_t> frame_order(const ParcoordsScene& s, const std::vector<double>& doi) {
  if (s.style.blend == Blend::Over) return drawing_order(doi);
  std::vector<std::size_t> order(doi.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  return order;
}

class ParcoordsIncremental : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    const int n = int(s_.view.axes.size());
    flipped_ = n / 2;
    for (int a = n - 1; a >= 0; --a)
      if (s_.view.axes[std::size_t(a)].flip) flipped_ = a;
    ParcoordsScene before = s_;
    before.view.axes[std::size_t(flipped_)].flip = !before.view.axes[std::size_t(flipped_)].flip;
    before_doi_ = scene_doi(before, threads_);
    before_order_ = frame_order(before, before_doi_);
    before_rgba_ = ordered_rgba(before.style, before_doi_, before_order_);
    std::vector<bool> all(std::size_t(s_.layout.gaps()), true);
    layers_.assign(std::size_t(s_.layout.width) * std::size_t(s_.layout.height) * 4, 0.0f);
    draw(before, before_order_, before_rgba_, all, layers_);
  }

  RenderOutput render() override {
    const Layout& l = s_.layout;
    const auto doi = scene_doi(s_, threads_);
    const bool same_doi = doi == before_doi_;
    std::vector<bool> redraw(std::size_t(l.gaps()), !same_doi);
    if (flipped_ > 0) redraw[std::size_t(flipped_ - 1)] = true;
    if (flipped_ < l.gaps()) redraw[std::size_t(flipped_)] = true;
    std::vector<float> acc = layers_;
    WorkSum w;
    if (same_doi) {
      w = draw(s_, before_order_, before_rgba_, redraw, acc);
    } else {
      const auto order = frame_order(s_, doi);
      w = draw(s_, order, ordered_rgba(s_.style, doi, order), redraw, acc);
    }
    RenderOutput out;
    out.image = scanline_image(s_, acc);
    out.rows = doi;
    double gaps = 0;
    for (bool r : redraw) gaps += r;
    out.counters["gap_rasterizations"] = gaps;
    out.counters["full_frame_gaps"] = l.gaps();
    out.counters["flipped_axis"] = flipped_;
    out.counters["segments_drawn"] = w.drawn;
    out.counters["pixels_touched"] = w.touched;
    out.counters["nan_segments_skipped"] = w.skipped;
    return out;
  }

  std::size_t model_bytes() const override { return (s_.table ? s_.table->bytes() : 0) + layers_.size() * sizeof(float); }

 private:
  struct WorkSum {
    double drawn = 0, touched = 0, skipped = 0;
  };

  // Clears and redraws the gaps flagged in `gaps` of state `s` into acc (4 floats per pixel).
  WorkSum draw(const ParcoordsScene& s, const std::vector<std::size_t>& order, const std::vector<std::array<float, 4>>& rgba,
               const std::vector<bool>& gaps, std::vector<float>& acc) const {
    const Layout& l = s.layout;
    std::vector<std::vector<float>> ys(s.view.axes.size());
    for (std::size_t a = 0; a < ys.size(); ++a) {
      const bool used = (a > 0 && gaps[a - 1]) || (a < gaps.size() && gaps[a]);
      if (used) ys[a] = pixel_heights(s, a, order, threads_);
    }
    std::vector<Tile> tiles;
    for (const Tile& t : frame_tiles(l, kTileColumns))
      if (gaps[std::size_t(t.gap)]) tiles.push_back(t);
    std::vector<TileWork> work(tiles.size());
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
      const Tile& tile = tiles[t];
      for (int py = 0; py < l.height; ++py)
        std::fill_n(&acc[(std::size_t(py) * std::size_t(l.width) + std::size_t(tile.x0)) * 4], std::size_t(tile.x1 - tile.x0) * 4, 0.0f);
      work[t] = scanline_tile(s, tile, ys, rgba, acc);
    });
    WorkSum sum;
    for (std::size_t t = 0; t < tiles.size(); ++t) {
      sum.touched += work[t].touched;
      if (t == 0 || tiles[t].gap != tiles[t - 1].gap) sum.drawn += work[t].drawn, sum.skipped += work[t].skipped;
    }
    return sum;
  }

  int threads_ = 0;
  int flipped_ = 0;
  ParcoordsScene s_;
  std::vector<double> before_doi_;
  std::vector<std::size_t> before_order_;
  std::vector<std::array<float, 4>> before_rgba_;
  std::vector<float> layers_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_incremental, "parcoords", "incremental",
                               "axis flip redraws only the flipped axis's two gaps over cached per-gap layers (scanline lines; a full redraw when the flip changes a DOI)",
                               false, std::vector<std::string>{"render"}, [] { return std::make_unique<ParcoordsIncremental>(); });

}  // namespace fcv::parcoords
