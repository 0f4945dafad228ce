#include "accelerated/twolevel/voxel_lists.h"

#include "accelerated/twolevel/gradient_code.h"
#include "core/parallel.h"
#include "reference/twolevel/representative.h"

#include <algorithm>
#include <climits>
#include <stdexcept>

namespace fcv::shearwarp {

namespace {

// Whether a style can draw the voxel (see the header: voxels no style draws are left out).
bool style_draws(const BoundScene& b, const ObjectStyle& style, float value, int i, int j, int k) {
  if (!style.visible) return false;
  if (style.voxel_colours) return (*b.voxel_colours)[b.grid().index(i, j, k)][3] > 0;
  switch (style.mode) {
    case LocalMode::Dvr: return (*style.tf)(value)[3] * b.modulation(style, i, j, k) > 0;
    case LocalMode::Mip:
    case LocalMode::Lmip: return true;
    case LocalMode::Xray: return value != 0;
    case LocalMode::Surface: return value >= *style.iso;
    case LocalMode::Contour:
      return contour_surfaceness(style.contour, b.gradient_magnitude(i, j, k)) * b.modulation(style, i, j, k) > 0;
  }
  return true;
}

// The styles a voxel of `object` may be drawn in: its own and its clipped parts'.
std::vector<int> reachable_styles(const TwoLevelScene& s, int object) {
  std::vector<int> out = {object};
  for (const ClipPlane& plane : s.clip_planes)
    if (plane.applies_to(s.styles[std::size_t(object)].label)) {
      const int clipped = plane.clipped_style[std::size_t(object)];
      if (clipped >= 0 && std::find(out.begin(), out.end(), clipped) == out.end()) out.push_back(clipped);
    }
  return out;
}

std::uint16_t saturating(std::size_t n) { return std::uint16_t(std::min<std::size_t>(n, 65535)); }

}  // namespace

VoxelLists::VoxelLists(const BoundScene& scene, int threads, int gradient_bits)
    : scene_(&scene), code_(gradient_bits) {
  const Grid& g = scene.grid();
  std::vector<std::uint16_t> normals(g.voxel_count(), code_.zero());
  if (!scene.gradients.g.empty())
    parallel_for(0, std::size_t(g.dims[2]), threads, [&](std::size_t k) {
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i) {
          const std::size_t v = g.index(i, j, int(k));
          normals[v] = code_.encode(scene.gradients.g[v]);
        }
    });
  parallel_for(0, 3, threads, [&](std::size_t axis) { build_axis(int(axis), normals); });
  apply_clipping(threads);
}

std::size_t VoxelLists::bytes() const {
  std::size_t n = 0;
  for (const RenderList& l : lists_)
    n += l.voxels.size() * sizeof(ListVoxel) + l.keys.size() * sizeof(std::uint32_t) +
         l.entries.size() * sizeof(RenderListEntry);
  return n;
}

void VoxelLists::build_axis(int axis, const std::vector<std::uint16_t>& normals) {
  const BoundScene& b = *scene_;
  const TwoLevelScene& s = b.scene;
  const Grid& g = b.grid();
  RenderList& list = lists_[std::size_t(axis)];
  list.frame = AxisFrame::of(axis);
  const AxisFrame f = list.frame;
  const int depths = g.dims[std::size_t(f.axis)], rows = g.dims[std::size_t(f.row)], columns = g.dims[std::size_t(f.column)];
  list.depth_count = depths;

  std::vector<std::vector<int>> styles_of(s.object_count);
  for (std::size_t o = 0; o < s.object_count; ++o) styles_of[o] = reachable_styles(s, int(o));
  std::vector<std::pair<int, ListVoxel>> slice;  // the stored voxels of one slice with their object
  for (int d = 0; d < depths; ++d) {
    slice.clear();
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c) {
        const auto p = f.index(c, r, d);
        const std::size_t v = g.index(p[0], p[1], p[2]);
        const int object = b.object_of_label[b.labels.labels[v]];
        if (object < 0) continue;
        const float value = b.volume->values[v];
        bool drawn = false;
        for (int style : styles_of[std::size_t(object)])
          drawn = drawn || style_draws(b, s.styles[std::size_t(style)], value, p[0], p[1], p[2]);
        if (!drawn) continue;
        ListVoxel lv;
        lv.column = std::uint16_t(c);
        lv.row = std::uint16_t(r);
        lv.normal = normals[v];
        lv.value = value;
        slice.push_back({object, lv});
      }
    // One entry per object present, each by row, then column (the scan order).
    std::stable_sort(slice.begin(), slice.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t n = 0; n < slice.size(); ++n) {
      if (n == 0 || slice[n].first != slice[n - 1].first) {
        RenderListEntry e;
        e.object = slice[n].first;
        e.depth = d;
        e.begin = std::uint32_t(list.voxels.size());
        list.entries.push_back(std::move(e));
      }
      list.voxels.push_back(slice[n].second);
      list.keys.push_back((std::uint32_t(slice[n].second.row) << 16) | slice[n].second.column);
      RenderListEntry& e = list.entries.back();
      e.end = e.end_mark = std::uint32_t(list.voxels.size());  // runs: apply_clipping
    }
  }
}

void VoxelLists::partition_entry(RenderList& list, RenderListEntry& e) {
  const BoundScene& b = *scene_;
  const AxisFrame f = list.frame;
  // The key orders the entry: the object's own style first, then clipped parts by style,
  // removed voxels last (behind the end mark); by row, then column, inside each group.
  auto key = [&](const ListVoxel& v) {
    const auto p = f.index(v.column, v.row, e.depth);
    const int style = b.scene.clip_planes.empty() ? e.object : b.style_at(e.object, p[0], p[1], p[2]);
    return style == e.object ? -1 : style < 0 ? INT_MAX : style;
  };
  auto first = list.voxels.begin() + e.begin, last = list.voxels.begin() + e.end;
  std::vector<std::pair<int, ListVoxel>> keyed;
  keyed.reserve(e.end - e.begin);
  for (auto it = first; it != last; ++it) keyed.push_back({key(*it), *it});
  std::sort(keyed.begin(), keyed.end(), [](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    return x.second.row != y.second.row ? x.second.row < y.second.row : x.second.column < y.second.column;
  });
  e.runs.clear();
  e.end_mark = e.end;
  for (std::size_t n = 0; n < keyed.size(); ++n) {
    const std::uint32_t at = e.begin + std::uint32_t(n);
    list.voxels[at] = keyed[n].second;
    list.keys[at] = (std::uint32_t(keyed[n].second.row) << 16) | keyed[n].second.column;
    const int k = keyed[n].first;
    if (k == INT_MAX) {
      if (e.end_mark == e.end) e.end_mark = at;
      continue;
    }
    const int style = k < 0 ? e.object : k;
    if (e.runs.empty() || e.runs.back().style != style) e.runs.push_back({style, at, at});
    e.runs.back().end = at + 1;
  }
}

std::array<float, 4> classify_sample(const ObjectStyle& style, float value, double gradient_magnitude,
                                     double modulation, const Eigen::Vector3d& p_index) {
  switch (style.mode) {
    case LocalMode::Dvr: {
      const Eigen::Vector4f c = (*style.tf)(value);
      return {c[0], c[1], c[2], float(double(c[3]) * modulation)};
    }
    case LocalMode::Mip:
    case LocalMode::Lmip:
    case LocalMode::Surface: return {float(modulation), 0, 0, 0};
    case LocalMode::Xray: break;
    case LocalMode::Contour: {
      const double g = contour_surfaceness(style.contour, gradient_magnitude);
      const double level = level_line_weight(style.contour.level_lines, p_index);
      return {float(g), float(modulation), float(level * g * modulation), 0.0f};
    }
  }
  return {0, 0, 0, 0};
}

void VoxelLists::classify_entry(RenderList& list, const RenderListEntry& e) {
  const BoundScene& b = *scene_;
  const AxisFrame f = list.frame;
  for (const StyleRun& run : e.runs) {
    const ObjectStyle& style = b.scene.styles[std::size_t(run.style)];
    for (std::uint32_t n = run.begin; n < run.end; ++n) {
      ListVoxel& v = list.voxels[n];
      const auto p = f.index(v.column, v.row, e.depth);
      v.sample = {0, 0, 0, 0};
      if (!style.visible) continue;
      if (style.voxel_colours) {  // the caller's colour and opacity, as they are
        const Eigen::Vector4f& c = (*b.voxel_colours)[b.grid().index(p[0], p[1], p[2])];
        v.sample = {c[0], c[1], c[2], c[3]};
        continue;
      }
      const double gradient_magnitude = style.mode == LocalMode::Contour ? b.gradient_magnitude(p[0], p[1], p[2]) : 0.0;
      v.sample = classify_sample(style, v.value, gradient_magnitude, b.modulation(style, p[0], p[1], p[2]),
                                 Eigen::Vector3d(p[0], p[1], p[2]));
    }
  }
}

void VoxelLists::apply_clipping(int threads) {
  for (RenderList& list : lists_)
    parallel_for(0, list.entries.size(), threads, [&](std::size_t n) {
      partition_entry(list, list.entries[n]);
      classify_entry(list, list.entries[n]);
    });
  update_runs(threads);
}

// The style drawn at every voxel (-1: no object, or removed by a clipping plane), and from it
// the runs of equal style along each axis, in both directions, for every stored voxel.
void VoxelLists::update_runs(int threads) {
  const BoundScene& b = *scene_;
  const Grid& g = b.grid();
  std::vector<std::int16_t> style(g.voxel_count(), -1);
  parallel_for(0, std::size_t(g.dims[2]), threads, [&](std::size_t k) {
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const std::size_t v = g.index(i, j, int(k));
        const int object = b.object_of_label[b.labels.labels[v]];
        if (object >= 0) style[v] = std::int16_t(b.style_at(object, i, j, int(k)));
      }
  });
  parallel_for(0, 3, threads, [&](std::size_t axis) {
    RenderList& list = lists_[axis];
    const AxisFrame f = list.frame;
    const int depths = g.dims[std::size_t(f.axis)], rows = g.dims[std::size_t(f.row)], columns = g.dims[std::size_t(f.column)];
    std::array<int, 3> unit{0, 0, 0};
    unit[std::size_t(f.axis)] = 1;
    const std::size_t stride = g.index(unit[0], unit[1], unit[2]);
    std::vector<std::uint16_t> before(g.voxel_count(), 0), after(g.voxel_count(), 0);
    for (int d = 1; d < depths; ++d)
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < columns; ++c) {
          const auto p = f.index(c, r, d);
          const std::size_t v = g.index(p[0], p[1], p[2]);
          if (style[v] >= 0 && style[v] == style[v - stride]) before[v] = saturating(std::size_t(before[v - stride]) + 1);
        }
    for (int d = depths - 2; d >= 0; --d)
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < columns; ++c) {
          const auto p = f.index(c, r, d);
          const std::size_t v = g.index(p[0], p[1], p[2]);
          if (style[v] >= 0 && style[v] == style[v + stride]) after[v] = saturating(std::size_t(after[v + stride]) + 1);
        }
    for (const RenderListEntry& e : list.entries)
      for (std::uint32_t n = e.begin; n < e.end; ++n) {
        ListVoxel& lv = list.voxels[n];
        const auto p = f.index(lv.column, lv.row, e.depth);
        const std::size_t v = g.index(p[0], p[1], p[2]);
        lv.run_before = before[v];
        lv.run_after = after[v];
      }
  });
}

bool VoxelLists::pre_classified_scene(const BoundScene& scene) {
  if (!scene.scene.clip_planes.empty() || !scene.voxel_colours) return false;
  for (std::size_t o = 0; o < scene.scene.object_count; ++o)
    if (!scene.scene.styles[o].voxel_colours || scene.scene.styles[o].mode != LocalMode::Dvr) return false;
  return true;
}

VoxelLists VoxelLists::pre_classified(const BoundScene& scene, int threads, unsigned axes, int gradient_bits) {
  if (!pre_classified_scene(scene))
    throw std::invalid_argument("VoxelLists::pre_classified: a style without voxel colours, or clipping planes");
  VoxelLists lists(scene, gradient_bits, Empty{});
  const Grid& g = scene.grid();
  // Per voxel: its object (-1: none; what the runs compare, as update_runs' styles without
  // clipping planes) and the object storing it (-1: none, or invisible, or opacity 0: style_draws).
  std::vector<std::int16_t> object(g.voxel_count(), -1), stored_object(g.voxel_count(), -1);
  const std::size_t slab = std::size_t(g.dims[0]) * std::size_t(g.dims[1]);
  parallel_for(0, std::size_t(g.dims[2]), threads, [&](std::size_t k) {
    for (std::size_t v = k * slab; v < (k + 1) * slab; ++v) {
      const int o = scene.object_of_label[scene.labels.labels[v]];
      if (o < 0) continue;
      object[v] = std::int16_t(o);
      if (scene.scene.styles[std::size_t(o)].visible && (*scene.voxel_colours)[v][3] > 0) stored_object[v] = std::int16_t(o);
    }
  });
  for (int axis = 0; axis < 3; ++axis)
    if (axes & (1u << axis)) lists.build_pre_classified_axis(axis, stored_object, object, threads);
  return lists;
}

// Visits the voxels with index coordinate p[fixed] = at in memory order (x fastest), or in
// reverse memory order: body(p, v). What the passes of build_pre_classified_axis read, so that
// they stream through the grid whatever the principal axis.
namespace {

template <class Body>
void for_each_in_plane(const Grid& g, int fixed, int at, bool reverse, const Body& body) {
  std::array<int, 3> lo{0, 0, 0}, hi = g.dims;
  lo[std::size_t(fixed)] = at;
  hi[std::size_t(fixed)] = at + 1;
  std::array<int, 3> p{};
  if (!reverse) {
    for (p[2] = lo[2]; p[2] < hi[2]; ++p[2])
      for (p[1] = lo[1]; p[1] < hi[1]; ++p[1])
        for (p[0] = lo[0]; p[0] < hi[0]; ++p[0]) body(p, g.index(p[0], p[1], p[2]));
  } else {
    for (p[2] = hi[2] - 1; p[2] >= lo[2]; --p[2])
      for (p[1] = hi[1] - 1; p[1] >= lo[1]; --p[1])
        for (p[0] = hi[0] - 1; p[0] >= lo[0]; --p[0]) body(p, g.index(p[0], p[1], p[2]));
  }
}

}  // namespace

// One principal axis of pre_classified(): the runs of equal object along the axis (as
// update_runs), the stored voxels counted per (slice, row, object), the entries laid out by
// depth, then object, and every voxel written at its row's cursor, so that each entry is by row,
// then column (build_axis' order). Every pass runs over planes of one index axis in parallel,
// each plane in memory order: the runs over planes across the principal axis (a ray lies in
// one plane), the counts and the voxels over planes of constant depth or row (a cursor is
// advanced by one plane only, in increasing column order).
void VoxelLists::build_pre_classified_axis(int axis, const std::vector<std::int16_t>& stored_object,
                                           const std::vector<std::int16_t>& object, int threads) {
  const BoundScene& b = *scene_;
  const Grid& g = b.grid();
  RenderList& list = lists_[std::size_t(axis)];
  list.frame = AxisFrame::of(axis);
  const AxisFrame f = list.frame;
  const int depths = g.dims[std::size_t(f.axis)], rows = g.dims[std::size_t(f.row)];
  list.depth_count = depths;
  std::array<int, 3> unit{0, 0, 0};
  unit[std::size_t(f.axis)] = 1;
  const std::size_t stride = g.index(unit[0], unit[1], unit[2]);

  // Runs along the axis, before (forward pass) and after (backward pass) every voxel.
  const int ray_plane = axis == 2 ? 1 : 2;  // an index axis across the principal one
  const std::size_t last = std::size_t(depths - 1);
  std::vector<std::uint16_t> before(g.voxel_count()), after(g.voxel_count());
  parallel_for(0, std::size_t(g.dims[std::size_t(ray_plane)]), threads, [&](std::size_t q) {
    for_each_in_plane(g, ray_plane, int(q), false, [&](const std::array<int, 3>& p, std::size_t v) {
      const bool joined = p[std::size_t(axis)] > 0 && object[v] >= 0 && object[v] == object[v - stride];
      before[v] = joined ? saturating(std::size_t(before[v - stride]) + 1) : 0;
    });
    for_each_in_plane(g, ray_plane, int(q), true, [&](const std::array<int, 3>& p, std::size_t v) {
      const bool joined = std::size_t(p[std::size_t(axis)]) < last && object[v] >= 0 && object[v] == object[v + stride];
      after[v] = joined ? saturating(std::size_t(after[v + stride]) + 1) : 0;
    });
  });

  // Stored voxels per (slice, row, object), then the entries and each row's first voxel.
  const int cursor_plane = axis == 1 ? f.axis : 2;  // the depth or the row axis, the outermost such
  const std::size_t objects = b.scene.object_count;
  auto slot = [&](const std::array<int, 3>& p, int o) {
    return (std::size_t(p[std::size_t(f.axis)]) * std::size_t(rows) + std::size_t(p[std::size_t(f.row)])) * objects + std::size_t(o);
  };
  std::vector<std::uint32_t> cursor(std::size_t(depths) * std::size_t(rows) * objects, 0);
  parallel_for(0, std::size_t(g.dims[std::size_t(cursor_plane)]), threads, [&](std::size_t q) {
    for_each_in_plane(g, cursor_plane, int(q), false, [&](const std::array<int, 3>& p, std::size_t v) {
      if (stored_object[v] >= 0) ++cursor[slot(p, stored_object[v])];
    });
  });
  std::uint32_t total = 0;
  for (int d = 0; d < depths; ++d)
    for (std::size_t o = 0; o < objects; ++o) {
      const std::uint32_t begin = total;
      for (int r = 0; r < rows; ++r) {
        std::uint32_t& c = cursor[(std::size_t(d) * std::size_t(rows) + std::size_t(r)) * objects + o];
        const std::uint32_t n = c;
        c = total;
        total += n;
      }
      if (total == begin) continue;
      RenderListEntry e;
      e.object = int(o);
      e.depth = d;
      e.begin = begin;
      e.end = e.end_mark = total;
      e.runs = {{int(o), e.begin, e.end}};
      list.entries.push_back(std::move(e));
    }
  list.voxels.resize(total);
  list.keys.resize(total);

  // The voxels, classified by their colours (classify_entry's voxel colours).
  const bool has_normals = !b.gradients.g.empty();
  parallel_for(0, std::size_t(g.dims[std::size_t(cursor_plane)]), threads, [&](std::size_t q) {
    for_each_in_plane(g, cursor_plane, int(q), false, [&](const std::array<int, 3>& p, std::size_t v) {
      const int o = stored_object[v];
      if (o < 0) return;
      const std::uint32_t at = cursor[slot(p, o)]++;
      const int c = p[std::size_t(f.column)], r = p[std::size_t(f.row)];
      ListVoxel& lv = list.voxels[at];
      lv.column = std::uint16_t(c);
      lv.row = std::uint16_t(r);
      lv.normal = has_normals ? code_.encode(b.gradients.g[v]) : code_.zero();
      lv.run_before = before[v];
      lv.run_after = after[v];
      lv.value = b.volume->values[v];
      const Eigen::Vector4f& colour = (*b.voxel_colours)[v];
      lv.sample = {colour[0], colour[1], colour[2], colour[3]};
      list.keys[at] = (std::uint32_t(r) << 16) | std::uint32_t(c);
    });
  });
}

void VoxelLists::classify(int threads) {
  for (RenderList& list : lists_)
    parallel_for(0, list.entries.size(), threads, [&](std::size_t n) { classify_entry(list, list.entries[n]); });
}

}  // namespace fcv::shearwarp
