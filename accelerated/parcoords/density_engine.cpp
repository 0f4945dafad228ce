// The aggregated density frame (density_engine.h).
#include "accelerated/parcoords/density_engine.h"

#include "accelerated/parcoords/frame_tiles.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>

namespace fcv::parcoords {

namespace {

constexpr std::size_t kHeightBlock = 1 << 15;
constexpr std::size_t kPass = 256;  // bins whose positions are computed (vectorized) before their deposits

struct Bin {
  float sl, sr, w0, w1;
};

// A gap's lines to draw (structure of arrays): left height, height change over the gap, half box
// width, and the box's density per unit height times the two weights.
struct Lines {
  std::vector<float> a, dy, half, q0, q1;
  void add(float yl, float yr, float w0, float w1, float gap_width, float line_width) {
    const float d = yr - yl, s = d / gap_width;
    const float h = line_width * std::sqrt(1.0f + s * s), len = std::sqrt(h * h + s * s);
    const float q = h / len;
    a.push_back(yl);
    dy.push_back(d);
    half.push_back(0.5f * len);
    q0.push_back(q * w0);
    q1.push_back(q * w1);
  }
  std::size_t size() const { return a.size(); }
};

}  // namespace

DensityRows density_rows(const Style& st, const std::vector<double>& doi) {
  DensityRows r;
  r.w0.resize(doi.size());
  r.w1.resize(doi.size());
  for (std::size_t i = 0; i < doi.size(); ++i) {
    const double d = doi[i], a = st.opacity(d);
    r.w0[i] = float(a * (1 - d));
    r.w1[i] = float(a * d);
  }
  return r;
}

std::vector<std::vector<float>> axis_pixel_heights(const ParcoordsScene& s, std::size_t step, int threads) {
  const std::size_t axes = s.view.axes.size(), n = (s.table->rows() + step - 1) / step;
  std::vector<std::vector<float>> ys(axes, std::vector<float>(n));
  const std::size_t blocks = (n + kHeightBlock - 1) / kHeightBlock;
  parallel_for(0, axes * blocks, threads, [&](std::size_t task) {
    const std::size_t a = task / blocks, b = task % blocks;
    const AxisMapping m = s.view.axes[a];
    const double* v = s.table->columns[m.column].values.data();
    const Layout& l = s.layout;
    float* out = ys[a].data();
    for (std::size_t k = b * kHeightBlock; k < std::min(n, (b + 1) * kHeightBlock); ++k) out[k] = float(l.pixel_y(m.normalized(v[k * step])));
  });
  return ys;
}

float auto_bin_px(double segments_per_gap) {
  // The coarsest bins that keep a margin over the fast-vs-reference bound (35 dB), measured
  // against the float scanline on the 12-axis procedural table at 10^6 rows and 1024x768:
  // kFine 1.5e5: 45.2 dB with 408,952 bins; 1e5: 42.1 dB, 277,587 bins; 5e4: 37.3 dB, 142,550
  // bins, but 31.9 dB on 6x10^5 rows at 320x240 (tests/parcoords CoarseAutoBins...); 2e4: 31.6 dB.
  constexpr double kFine = 1e5;
  return segments_per_gap <= kFine ? 1.0f : float(std::sqrt(segments_per_gap / kFine));
}

DensityStats draw_density(const ParcoordsScene& s, const std::vector<std::vector<float>>& ys, const DensityRows& rows, std::size_t step,
                          float weight_scale, float bin_px, const std::vector<bool>& gaps, std::vector<float>& acc, int threads) {
  const Layout& l = s.layout;
  const int ngaps = l.gaps(), H = l.height, W = l.width;
  const std::size_t n = ys.empty() ? 0 : ys[0].size();
  if (!(bin_px > 0)) bin_px = auto_bin_px(double(n));
  const int nb = std::max(1, int(std::ceil(float(H) / bin_px)));
  const float inv_bin = 1.0f / bin_px;
  auto wanted = [&](int g) { return gaps.empty() || gaps[std::size_t(g)]; };
  // 1. per gap, its lines: the non-empty bins in bin order, then the unbinned segments
  std::vector<Lines> lines(static_cast<std::size_t>(ngaps));
  std::vector<DensityStats> st(static_cast<std::size_t>(ngaps));
  parallel_for(0, std::size_t(ngaps), threads, [&](std::size_t g) {
    if (!wanted(int(g))) return;
    std::vector<Bin> hist(std::size_t(nb) * std::size_t(nb), Bin{0, 0, 0, 0});
    Lines& out = lines[g];
    DensityStats& ds = st[g];
    const float* yl = ys[g].data();
    const float* yr = ys[g + 1].data();
    const float gw = float(l.axis_x[g + 1] - l.axis_x[g]), lw = float(s.style.line_width);
    std::vector<std::array<float, 4>> loose;
    constexpr std::size_t kAhead = 16;  // prefetch the bin of the row kAhead rows on
    for (std::size_t k = 0; k < n; ++k) {
      if (k + kAhead < n) {
        const float pa = std::floor(yl[k + kAhead] * inv_bin), pb = std::floor(yr[k + kAhead] * inv_bin);
        if (pa >= 0 && pa < float(nb) && pb >= 0 && pb < float(nb)) __builtin_prefetch(&hist[std::size_t(pa) * std::size_t(nb) + std::size_t(pb)], 1);
      }
      const std::size_t r = k * step;
      const float a = yl[k], b = yr[k];
      if (a != a || b != b) {
        ++ds.skipped;
        continue;
      }
      const float c0 = rows.w0[r] * weight_scale, c1 = rows.w1[r] * weight_scale;
      const float bl = std::floor(a * inv_bin), br = std::floor(b * inv_bin);
      if (!(bl >= 0 && bl < float(nb) && br >= 0 && br < float(nb))) {
        loose.push_back({a, b, c0, c1});
        continue;
      }
      Bin& h = hist[std::size_t(bl) * std::size_t(nb) + std::size_t(br)];
      const float wsum = c0 + c1;
      h.sl += wsum * a;
      h.sr += wsum * b;
      h.w0 += c0;
      h.w1 += c1;
    }
    ds.segments = double(n) - ds.skipped;
    for (const Bin& h : hist) {
      const float wsum = h.w0 + h.w1;
      if (wsum > 0) out.add(h.sl / wsum, h.sr / wsum, h.w0, h.w1, gw, lw);
    }
    ds.bins = double(out.size());
    ds.unbinned = double(loose.size());
    for (const auto& q : loose) out.add(q[0], q[1], q[2], q[3], gw, lw);
    ds.gaps = 1;
  });
  // 2. tiles draw their gap's lines column by column
  std::vector<Tile> tiles;
  for (const Tile& t : frame_tiles(l, kTileColumns))
    if (wanted(t.gap)) tiles.push_back(t);
  std::vector<double> bin_columns(tiles.size(), 0);
  parallel_for(0, tiles.size(), threads, [&](std::size_t ti) {
    const Tile& tile = tiles[ti];
    const Lines& ln = lines[std::size_t(tile.gap)];
    const float x0 = float(l.axis_x[std::size_t(tile.gap)]), gw = float(l.axis_x[std::size_t(tile.gap) + 1]) - x0;
    // kAcc interleaved accumulators (bin i deposits into accumulator i mod kAcc): consecutive bins
    // lie close in the image, and one accumulator would chain their read-modify-writes
    constexpr std::size_t kAcc = 4;
    const std::size_t stride = std::size_t(H + 4) * 2;
    std::vector<float> e(stride * kAcc);
    alignas(32) int k0[kPass], k1[kPass];
    alignas(32) float f0[kPass], f1[kPass];
    const float lo = -1.0f, hi = float(H) + 1.0f;
    for (int px = tile.x0; px < tile.x1; ++px) {
      std::fill(e.begin(), e.end(), 0.0f);
      const float t = (float(px) + 0.5f - x0) / gw;
      for (std::size_t i0 = 0; i0 < ln.size(); i0 += kPass) {
        const std::size_t m = std::min(kPass, ln.size() - i0);
        const float* a = ln.a.data() + i0;
        const float* dy = ln.dy.data() + i0;
        const float* half = ln.half.data() + i0;
        for (std::size_t i = 0; i < m; ++i) {  // vectorized: the box ends and their steps
          const float y = a[i] + dy[i] * t;
          const float y0 = std::min(std::max(y - half[i], lo), hi), y1 = std::min(std::max(y + half[i], lo), hi);
          const float g0 = std::floor(y0), g1 = std::floor(y1);
          k0[i] = (int(g0) + 1) * 2;
          k1[i] = (int(g1) + 1) * 2;
          f0[i] = y0 - g0;
          f1[i] = y1 - g1;
        }
        const float* q0 = ln.q0.data() + i0;
        const float* q1 = ln.q1.data() + i0;
        for (std::size_t i = 0; i < m; ++i) {
          float* acc_i = e.data() + ((i0 + i) % kAcc) * stride;
          const float a0 = q0[i], a1 = q1[i];
          float* p0 = acc_i + k0[i];
          float* p1 = acc_i + k1[i];
          const float u0 = f0[i], u1 = f1[i];
          p0[0] += a0 - a0 * u0;
          p0[1] += a1 - a1 * u0;
          p0[2] += a0 * u0;
          p0[3] += a1 * u0;
          p1[0] -= a0 - a0 * u1;
          p1[1] -= a1 - a1 * u1;
          p1[2] -= a0 * u1;
          p1[3] -= a1 * u1;
        }
      }
      // coverage of pixel row py = prefix sum of the steps up to index py + 1 (accumulators in order)
      float c0 = 0, c1 = 0;
      for (std::size_t j = 0; j < kAcc; ++j) c0 += e[j * stride], c1 += e[j * stride + 1];
      for (int py = 0; py < H; ++py) {
        const std::size_t k = std::size_t(py + 1) * 2;
        for (std::size_t j = 0; j < kAcc; ++j) c0 += e[j * stride + k], c1 += e[j * stride + k + 1];
        float* p = &acc[(std::size_t(py) * std::size_t(W) + std::size_t(px)) * 2];
        p[0] = std::max(c0, 0.0f);  // the prefix sums cancel to rounding outside the lines
        p[1] = std::max(c1, 0.0f);
      }
    }
    bin_columns[ti] = double(ln.size()) * double(tile.x1 - tile.x0);
  });
  DensityStats total;
  for (const auto& d : st) {
    total.segments += d.segments;
    total.skipped += d.skipped;
    total.bins += d.bins;
    total.unbinned += d.unbinned;
    total.gaps += d.gaps;
  }
  for (double b : bin_columns) total.bin_columns += b;
  return total;
}

Image density_image(const ParcoordsScene& s, const std::vector<float>& acc, int threads) {
  const Layout& l = s.layout;
  const Style& st = s.style;
  Image image(l.width, l.height);
  const std::size_t W = std::size_t(l.width);
  // the tone map (one exp per covered pixel) row by row in parallel: each pixel is its own
  parallel_for(0, std::size_t(l.height), threads, [&](std::size_t y) {
    for (std::size_t i = y * W; i < (y + 1) * W; ++i) {
      const double a0 = acc[2 * i], a1 = acc[2 * i + 1];
      std::array<double, 3> rgb{};
      for (int k = 0; k < 3; ++k) rgb[std::size_t(k)] = a0 * st.context_color[std::size_t(k)] + a1 * st.focus_color[std::size_t(k)];
      const auto v = density_tone_map(st, rgb[0], rgb[1], rgb[2], a0 + a1);
      for (int k = 0; k < 4; ++k) image.pixels[4 * i + std::size_t(k)] = float(v[std::size_t(k)]);
    }
  });
  finish_frame(s, image);
  return image;
}

}  // namespace fcv::parcoords
