// The shear-warp projection of the compact voxel lists (compact_shear_warp.h).
#include "accelerated/twolevel/compact_shear_warp.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace fcv::shearwarp {

// What one frame's projection needs besides the buffers.
CompactShearWarpRenderer::CompactShearWarpRenderer(const BoundScene& scene, const CompactLists& lists,
                                                   ShearWarpOptions options)
    : scene_(&scene), lists_(&lists), options_(options) {
  for (const auto& s : scene.scene.styles) kernel_of_style_.push_back(kernels::kernel_of(s));
}

// The local representative into the global buffer (thesis §2.4: "flush").
void CompactShearWarpRenderer::flush(const Frame& frame, std::size_t pixel) {
  LocalPixel& local = local_[pixel];
  if (local.style < 0) return;
  const int kernel = kernel_of_style_[std::size_t(local.style)];
  if (kernel != kernels::kHidden) {
    const Representative r =
        kernels::representative_of(*scene_, lists_->code(), frame.view, local.style, kernel, local.state);
    GlobalPixel& g = global_[pixel];
    const float opacity = kernels::combine_global(scene_->scene.global, r, g.rgba, g.best);
    if (frame.terminate && opacity >= frame.termination) opaque_.mark(pixel);
  }
  local.style = -1;
}

// The voxels of one style run of one entry whose base-plane row lies in [row_begin, row_end),
// span by span. `Coded`: the classification is palette-coded.
template <int K, bool Perspective, bool Coded>
std::size_t CompactShearWarpRenderer::project_run(const Frame& frame, const CompactEntry& entry, const CompactRun& run,
                                                  int row_begin, int row_end, std::size_t& visited,
                                                  std::vector<PendingVoxel>& pending) {
  const Factorization& f = *frame.f;
  const Factorization::Slice& slice = f.slices[std::size_t(entry.depth)];
  const CompactList& list = lists_->list(f.frame.axis);
  auto base_row_of = [&](int row) { return base_row(slice, Perspective, row); };
  auto base_column_of = [&](int column) { return base_column(slice, Perspective, column); };
  // The first column >= `from` whose base column is >= `open` (base columns grow with the column).
  auto first_column_at = [&](int open, int from) {
    if constexpr (!Perspective) {
      return std::max(from, open - slice.column_shift);
    } else {
      int c = std::max(from, int(std::ceil((open - 0.5 - slice.column_offset) / slice.scale)));
      while (c > from && base_column_of(c - 1) >= open) --c;
      while (base_column_of(c) < open) ++c;
      return c;
    }
  };

  // Spans are sorted by row inside a run: the band's spans are one contiguous range.
  const CompactSpan* spans = list.spans.data();
  const CompactSpan* first = std::partition_point(spans + run.span_begin, spans + run.span_end,
                                                  [&](const CompactSpan& s) { return base_row_of(s.row) < row_begin; });
  const CompactSpan* last = std::partition_point(first, spans + run.span_end,
                                                 [&](const CompactSpan& s) { return base_row_of(s.row) < row_end; });
  if (first == last) return 0;
  visited += last->first - first->first;  // `last` is a span or the end mark: its first voxel bounds the range

  const int style_id = run.style;
  const int depth = entry.depth;
  const bool ascending = f.ascending;
  const kernels::RunConstants c =
      kernels::run_constants<K>(tables_, *scene_, lists_->code(), frame, style_id, depth, int(f.slices.size()));

  const bool terminate = frame.terminate;
  const bool skip_runs = terminate && opaque_.linked();
  const CompactVoxel* voxels = list.voxels.data();
  const float* values = list.value.data();
  const std::array<float, 4>* palette = lists_->palette().data();
  const std::array<float, 4>* samples = list.samples.data();
  const int width = f.width;
  std::size_t processed = 0;

  // One voxel on an open pixel into its local representative (two-level rendering, thesis §2.4).
  auto process = [&](std::uint32_t at, std::size_t pixel, int voxel_column, int voxel_row) {
    LocalPixel& local = local_[pixel];
    if (local.style == style_id) {
      const int gap = ascending ? depth - local.last_depth : local.last_depth - depth;
      if (Perspective && gap == 0) return;  // a slice shrunk onto this pixel: its first voxel stands for it
      if (gap > 1 && kernels::new_crossing<K>(local.state, gap, ascending ? voxels[at].run_before : voxels[at].run_after)) {
        flush(frame, pixel);
        local.style = style_id;
        kernels::start_state(local.state, K);
      }
    } else {
      flush(frame, pixel);
      local.style = style_id;
      kernels::start_state(local.state, K);
    }
    local.last_depth = depth;
    ++processed;
    const float value = kernels::reads_value(K) ? values[at] : 0.0f;
    const std::uint16_t normal = voxels[at].normal;
    const float* sample = Coded ? palette[voxels[at].code].data() : samples[at].data();
    if (kernels::accumulate<K>(local.state, c, value, normal, sample, voxel_column, voxel_row)) opaque_.mark(pixel);
  };

  if constexpr (!Perspective)  // room for the range's voxels (only grows)
    if (pending.size() < last->first - first->first) pending.resize(last->first - first->first);
  std::size_t count = 0;
  const CompactSpan* span = first;
  std::uint32_t v = span->first, span_end = span[1].first;
  int row = span->row, column = span->column;
  int base_r = base_row_of(row);
  std::size_t row_pixel = std::size_t(base_r) * std::size_t(width);
  bool row_outside = row == slice.outside_rows[0] || row == slice.outside_rows[1];
  for (;;) {
    if (v == span_end) {  // the next span
      if (++span == last) break;
      v = span->first;
      span_end = span[1].first;
      column = span->column;
      if (span->row != row) {
        row = span->row;
        base_r = base_row_of(row);
        row_pixel = std::size_t(base_r) * std::size_t(width);
        row_outside = row == slice.outside_rows[0] || row == slice.outside_rows[1];
      }
    }
    const int base_col = base_column_of(column);
    const std::size_t pixel = row_pixel + std::size_t(base_col);
    if (terminate && opaque_.opaque(pixel)) {
      ++v, ++column;
      if (skip_runs) {
        // Every voxel of this row up to the next open pixel falls on an opaque one: pass over
        // them, in this span and the row's next spans (base columns grow with the column).
        const int open = opaque_.next_open(base_r, base_col);
        for (;;) {
          if (v == span_end) {
            if (span + 1 == last || span[1].row != row) break;
            ++span;
            v = span->first;
            span_end = span[1].first;
            column = span->column;
          }
          const int to = first_column_at(open, column);
          if (to == column) break;
          const std::uint32_t n = std::min(std::uint32_t(to - column), span_end - v);
          v += n;
          column += int(n);
          visited -= n;
        }
      }
      continue;
    }
    const std::uint32_t at = v;
    const int voxel_column = column;
    ++v, ++column;
    if (row_outside || voxel_column == slice.outside_columns[0] || voxel_column == slice.outside_columns[1]) continue;
    if constexpr (Perspective) process(at, pixel, voxel_column, row);
    else pending[count++] = {at, std::uint32_t(pixel), voxel_column, row};
  }
  // Parallel views: no two voxels of a run share a pixel, so which of them fall on open pixels
  // is known before any is projected; projected in the same order, with the records and local
  // pixels of the voxels a few places ahead prefetched (the sparse reads behind opaque runs are
  // latency-bound).
  constexpr std::size_t kAhead = 8;
  for (std::size_t n = 0; n < count; ++n) {
    if (n + kAhead < count) {
      __builtin_prefetch(voxels + pending[n + kAhead].at);
      __builtin_prefetch(&local_[pending[n + kAhead].pixel]);
      if constexpr (!Coded) __builtin_prefetch(samples + pending[n + kAhead].at);
    }
    process(pending[n].at, pending[n].pixel, pending[n].column, pending[n].row);
  }
  return processed;
}

void CompactShearWarpRenderer::project_band(const Frame& frame, int row_begin, int row_end, std::size_t& processed,
                                            std::size_t& visited) {
  const Factorization& f = *frame.f;
  const CompactList& list = lists_->list(f.frame.axis);
  const bool coded = lists_->palette_coded();
  std::vector<PendingVoxel> pending;  // the band's voxels on open pixels of one run (parallel views)
  const std::size_t n = list.entries.size();
  for (std::size_t e = 0; e < n; ++e) {
    const CompactEntry& entry = list.entries[f.ascending ? e : n - 1 - e];
    for (std::uint32_t r = entry.run_begin; r < entry.run_end; ++r) {
      const CompactRun& run = list.runs[r];
      auto go = [&](auto kernel) {
        constexpr int K = decltype(kernel)::value;
        if (f.perspective)
          processed += coded ? project_run<K, true, true>(frame, entry, run, row_begin, row_end, visited, pending)
                             : project_run<K, true, false>(frame, entry, run, row_begin, row_end, visited, pending);
        else
          processed += coded ? project_run<K, false, true>(frame, entry, run, row_begin, row_end, visited, pending)
                             : project_run<K, false, false>(frame, entry, run, row_begin, row_end, visited, pending);
      };
      kernels::dispatch(kernel_of_style_[std::size_t(run.style)], go);
    }
  }
  // The final pass: every pixel's last representative into the global buffer.
  for (std::size_t p = std::size_t(row_begin) * std::size_t(f.width); p < std::size_t(row_end) * std::size_t(f.width); ++p)
    flush(frame, p);
}

Image CompactShearWarpRenderer::render(const Camera& camera, int threads, std::map<std::string, double>* counters) {
  const BoundScene& b = *scene_;
  factorization_ = factorize(camera, b.grid());
  const Factorization& f = factorization_;

  const Frame frame = kernels::begin_frame(f, camera, b, lists_->code(), options_.termination_opacity, tables_);

  const std::size_t pixels = std::size_t(f.width) * std::size_t(f.height);
  local_.assign(pixels, LocalPixel{});
  global_.assign(pixels, GlobalPixel{});
  opaque_.reset(frame.terminate ? f.width : 0, frame.terminate ? f.height : 0, frame.terminate && options_.skip_opaque_runs);

  // Bands of scanlines, each owned by one task: the image does not depend on the thread count.
  const int bands = std::max(1, std::min(f.height, 4 * resolve_threads(threads)));
  std::vector<std::size_t> processed(std::size_t(bands), 0), visited(std::size_t(bands), 0);
  parallel_for(0, std::size_t(bands), threads, [&](std::size_t band) {
    const int row_begin = int(band * std::size_t(f.height) / std::size_t(bands));
    const int row_end = int((band + 1) * std::size_t(f.height) / std::size_t(bands));
    project_band(frame, row_begin, row_end, processed[band], visited[band]);
  });

  static_assert(sizeof(GlobalPixel) == 5 * sizeof(float));
  Image image = warp_base_plane_by_rows(f, camera, global_.empty() ? nullptr : global_[0].rgba, 5, threads);
  if (counters) {
    std::size_t total = 0, looked_at = 0;
    for (std::size_t n : processed) total += n;
    for (std::size_t n : visited) looked_at += n;
    (*counters)["voxels_stored"] = double(lists_->stored());
    (*counters)["voxels_processed"] = double(total);
    (*counters)["voxels_visited"] = double(looked_at);
    (*counters)["base_plane_pixels"] = double(pixels);
    (*counters)["spans_stored"] = double(lists_->list(f.frame.axis).spans.size() - 1);
  }
  return image;
}

}  // namespace fcv::shearwarp
