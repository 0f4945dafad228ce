// Variant "reference" of technique "parcoords" (TECHNIQUES.md §4, thesis ch. 5), both modes:
//  - render: every row's polyline, segment by segment, as anti-aliased lines of width w by exact
//    box-filtered coverage (core/draw2d.h exact_line_coverage: the area of the segment's
//    rectangle, clipped to its gap's pixel columns, inside each pixel), accumulated in double.
//    `over`: rows in drawing_order (context first, then by DOI), each composited over what is
//    below (premultiplied: dst = c src + (1 - c src_a) dst for coverage c); `density`: coverage-
//    weighted premultiplied colours summed (order-free), then density_tone_map. A segment with a
//    NaN end is skipped and counted (nan_segments_skipped).
//  - brush: the DOI column, one row at a time by brush_doi_of_row (core/brush.h), in double.
// Gaps own disjoint pixel columns (parcoords_scene.h Layout), so gaps run in parallel and the
// image does not depend on the thread count.
#include "core/draw2d.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "reference/parcoords/parcoords_scene.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace fcv::parcoords {

namespace {

class ParcoordsReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
    if (s_.mode == "render") {
      doi_ = scene_doi(s_, threads_);
      order_ = drawing_order(doi_);
    }
  }

  RenderOutput render() override { return s_.mode == "brush" ? brush() : draw(); }

  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  RenderOutput brush() const {
    RenderOutput out;
    const std::size_t rows = s_.table->rows();
    out.rows.resize(rows);
    constexpr std::size_t kBlock = 1024;
    parallel_for(0, (rows + kBlock - 1) / kBlock, threads_, [&](std::size_t b) {
      for (std::size_t r = b * kBlock; r < std::min(rows, (b + 1) * kBlock); ++r)
        out.rows[r] = brush_doi_of_row(s_.brushes, s_.brushes.result, *s_.table, s_.view, r);
    });
    out.counters["rows"] = double(rows);
    out.counters["brush_nodes"] = double(s_.brushes.nodes.size());
    summarize_selection(out);
    return out;
  }

  // The brush table of the report: rows fully selected (DOI = 1), rows touched (DOI > 0) and
  // the DOI histogram in kDoiHistogramBins equal bins over [0, 1] (DOI = 1 in the last).
  static void summarize_selection(RenderOutput& out) {
    constexpr int kDoiHistogramBins = 10;
    std::vector<double> histogram(kDoiHistogramBins, 0.0);
    double selected = 0, touched = 0;
    for (double d : out.rows) {
      selected += d >= 1.0;
      touched += d > 0.0;
      histogram[std::size_t(std::clamp(int(d * kDoiHistogramBins), 0, kDoiHistogramBins - 1))] += 1;
    }
    out.counters["rows_selected"] = selected;
    out.counters["rows_touched"] = touched;
    out.details["doi_histogram"] = histogram;
  }

  RenderOutput draw() const {
    const Layout& l = s_.layout;
    const Style& st = s_.style;
    const bool over = st.blend == Blend::Over;
    std::vector<double> acc(std::size_t(l.width) * std::size_t(l.height) * 4, 0.0);
    const int gaps = l.gaps();
    std::vector<double> drawn(std::size_t(gaps), 0), touched(std::size_t(gaps), 0), skipped(std::size_t(gaps), 0);
    parallel_for(0, std::size_t(gaps), threads_, [&](std::size_t g) {
      const double x0 = l.axis_x[g], x1 = l.axis_x[g + 1];
      for (std::size_t r : order_) {
        const double yl = s_.y(g, r), yr = s_.y(g + 1, r);
        if (std::isnan(yl) || std::isnan(yr)) {
          ++skipped[g];
          continue;
        }
        const auto c = line_rgba(st, doi_[r]);
        ++drawn[g];
        draw2d::exact_line_coverage({x0, l.pixel_y(yl)}, {x1, l.pixel_y(yr)}, st.line_width, x0, x1, l.width, l.height,
                                    [&](int px, int py, double cov) {
                                      double* p = &acc[(std::size_t(py) * std::size_t(l.width) + std::size_t(px)) * 4];
                                      const double keep = over ? 1.0 - cov * c[3] : 1.0;
                                      for (int k = 0; k < 4; ++k) p[k] = cov * c[std::size_t(k)] + keep * p[k];
                                      ++touched[g];
                                    });
      }
    });
    RenderOutput out;
    out.image = Image(l.width, l.height);
    for (std::size_t i = 0; i < acc.size(); i += 4) {
      const std::array<double, 4> v = over ? std::array<double, 4>{acc[i], acc[i + 1], acc[i + 2], acc[i + 3]}
                                           : density_tone_map(st, acc[i], acc[i + 1], acc[i + 2], acc[i + 3]);
      for (int k = 0; k < 4; ++k) out.image.pixels[i + std::size_t(k)] = float(v[std::size_t(k)]);
    }
    finish_frame(s_, out.image);
    out.rows = doi_;
    double d = 0, t = 0, sk = 0;
    for (int g = 0; g < gaps; ++g) d += drawn[std::size_t(g)], t += touched[std::size_t(g)], sk += skipped[std::size_t(g)];
    out.counters["segments_drawn"] = d;
    out.counters["pixels_touched"] = t;
    out.counters["gap_rasterizations"] = gaps;
    out.counters["nan_segments_skipped"] = sk;
    return out;
  }

  int threads_ = 0;
  ParcoordsScene s_;
  std::vector<double> doi_;
  std::vector<std::size_t> order_;
};

}  // namespace

FCV_REGISTER_VARIANT(parcoords_reference, "parcoords", "reference",
                     "exact box-filtered line coverage in double, over (context first, then by DOI) or density blend; brushes row by row",
                     false, [] { return std::make_unique<ParcoordsReference>(); });

}  // namespace fcv::parcoords
