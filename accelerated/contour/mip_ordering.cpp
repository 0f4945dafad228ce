#include "accelerated/contour/mip_ordering.h"

#include "core/error.h"
#include "core/parallel.h"
#include "reference/twolevel/representative.h"

#include <algorithm>

namespace fcv::shearwarp {

namespace {

bool projects_by_mip(const ObjectStyle& s) {
  return s.mode == LocalMode::Contour && !s.contour.level_lines.enabled &&
         (s.contour.compositing == ContourCompositing::Mip || s.contour.compositing == ContourCompositing::MipDepthCue);
}

}  // namespace

MipOrderedLists::MipOrderedLists(const BoundScene& b, const std::string& file, int threads, int gradient_bits)
    : code_(gradient_bits) {
  const TwoLevelScene& s = b.scene;
  int drawn = 0;
  for (std::size_t i = 0; i < s.styles.size(); ++i) {
    const ObjectStyle& style = s.styles[i];
    if (!style.visible) continue;
    if (!projects_by_mip(style))
      fail_input(file + ": objects", "shearwarp-mip-ordered needs every drawn object in contour mode with \"mip\" or "
                                     "\"mip-depth\" compositing and no level lines; " + style.name + " is not");
    ++drawn;
  }
  if (drawn > 1 && s.global != GlobalMode::Mip)
    fail_input(file + ": global", "shearwarp-mip-ordered projects in no depth order: with several drawn objects the "
                                  "global mode must be \"mip\"");

  const Grid& g = b.grid();
  struct Keyed { std::uint16_t style, normal; float magnitude; OrderedVoxel v; };
  std::vector<std::vector<Keyed>> per_slice(std::size_t(g.dims[2]));
  parallel_for(0, std::size_t(g.dims[2]), threads, [&](std::size_t k) {
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const int object = b.object_of_label[b.labels.at(i, j, int(k))];
        if (object < 0) continue;
        const int style = b.style_at(object, i, j, int(k));
        if (style < 0 || !s.styles[std::size_t(style)].visible) continue;
        const ObjectStyle& st = s.styles[std::size_t(style)];
        const double magnitude = b.gradient_magnitude(i, j, int(k));
        const double surfaceness = contour_surfaceness(st.contour, magnitude);
        const double m = b.modulation(st, i, j, int(k));
        if (!(surfaceness * m > 0)) continue;  // g = 0: never stored
        Keyed kv;
        kv.style = std::uint16_t(style);
        kv.normal = code_.encode(b.gradients.at(i, j, int(k)));
        kv.magnitude = float(magnitude);
        kv.v.index[0] = std::uint16_t(i);
        kv.v.index[1] = std::uint16_t(j);
        kv.v.index[2] = std::uint16_t(k);
        kv.v.style = std::uint16_t(style);
        kv.v.g = float(surfaceness);
        kv.v.modulation = float(m);
        per_slice[k].push_back(kv);
      }
  });
  std::vector<Keyed> all;
  for (auto& slice : per_slice) all.insert(all.end(), slice.begin(), slice.end());
  std::stable_sort(all.begin(), all.end(), [](const Keyed& a, const Keyed& b) {
    if (a.style != b.style) return a.style < b.style;
    if (a.normal != b.normal) return a.normal < b.normal;
    return a.magnitude > b.magnitude;
  });
  voxels_.reserve(all.size());
  for (std::size_t n = 0; n < all.size(); ++n) {
    if (n == 0 || all[n].style != all[n - 1].style || all[n].normal != all[n - 1].normal)
      groups_.push_back({all[n].style, all[n].normal, std::uint32_t(n), std::uint32_t(n)});
    voxels_.push_back(all[n].v);
    groups_.back().end = std::uint32_t(n + 1);
  }
}

Image MipOrderedRenderer::render(const Camera& camera, int threads, std::map<std::string, double>* counters) {
  const BoundScene& b = *scene_;
  const Factorization f = factorize(camera, b.grid());
  const Eigen::Vector3d view = camera.view_dir();
  view_weights_.resize(b.scene.styles.size());
  for (std::size_t s = 0; s < b.scene.styles.size(); ++s)
    if (b.scene.styles[s].mode == LocalMode::Contour) view_weights_[s].update(view, b.scene.styles[s].contour.exponent, lists_->code());
  const VoxelDepth depth = voxel_depth(f, b.grid(), view, b.summary.bounding_radius);
  const AxisFrame a = f.frame;
  const std::size_t pixels = std::size_t(f.width) * std::size_t(f.height);

  // Each chunk of groups projects into its own buffer of (key, intensity, style); the chunks
  // are then reduced by the maximum, which is exact in any order: the image does not depend on
  // the thread count. The key is the global MIP key of the representative (its opacity).
  struct Best { float key = -1, intensity = 0; int style = -1; };
  const auto& groups = lists_->groups();
  const auto& voxels = lists_->voxels();
  const std::size_t chunks = std::size_t(std::max(1, resolve_threads(threads)));
  std::vector<std::vector<Best>> buffers(chunks);
  std::vector<std::size_t> processed(chunks, 0), skipped_groups(chunks, 0);
  const float epsilon = float(epsilon_);
  parallel_for(0, chunks, threads, [&](std::size_t chunk) {
    std::vector<Best>& best = buffers[chunk];
    best.assign(pixels, Best{});
    for (std::size_t n = chunk; n < groups.size(); n += chunks) {
      const DirectionGroup& group = groups[n];
      const ObjectStyle& style = b.scene.styles[group.style];
      const float s = view_weights_[group.style].weight[group.normal];
      const bool depth_cue = style.contour.compositing == ContourCompositing::MipDepthCue;
      const float opacity = float(style.opacity);
      if (voxels[group.begin].g * s < epsilon) {  // group skipping
        ++skipped_groups[chunk];
        continue;
      }
      for (std::uint32_t i = group.begin; i < group.end; ++i) {
        const OrderedVoxel& v = voxels[i];
        if (v.g * s < epsilon) break;  // early stop: the rest of the group is dimmer
        const int d = v.index[a.axis], column = v.index[a.column], row = v.index[a.row];
        const Factorization::Slice& slice = f.slices[std::size_t(d)];
        if (slice.outside(column, row)) continue;  // as shear_warp.cpp: outside the slice's extent
        ++processed[chunk];
        const std::size_t pixel = std::size_t(base_row(slice, f.perspective, row)) * std::size_t(f.width) +
                                  std::size_t(base_column(slice, f.perspective, column));
        // As the depth-ordered projection computes it (shear_warp.cpp).
        float intensity = v.g * s * v.modulation;
        if (depth_cue) intensity *= float(depth_cue_weight(style.contour.depth_cue, depth.at(d, column, row)));
        const float key = opacity * std::min(intensity, 1.0f);
        Best& p = best[pixel];
        if (key > p.key || (key == p.key && group.style < p.style) ||
            (p.style == int(group.style) && intensity > p.intensity))
          p = {key, intensity, int(group.style)};
      }
    }
  });
  std::vector<Best>& best = buffers[0];
  for (std::size_t c = 1; c < chunks; ++c)
    for (std::size_t p = 0; p < pixels; ++p) {
      const Best& o = buffers[c][p];
      Best& m = best[p];
      if (o.key > m.key || (o.key == m.key && o.style < m.style) || (o.style == m.style && o.intensity > m.intensity))
        m = o;
    }
  std::vector<float> rgba(pixels * 4, 0.0f);
  parallel_for(0, std::size_t(f.height), threads, [&](std::size_t y) {
    for (std::size_t p = y * std::size_t(f.width); p < (y + 1) * std::size_t(f.width); ++p) {
      if (best[p].style < 0) continue;
      const Rgba c = contour_representative(b.scene.styles[std::size_t(best[p].style)], best[p].intensity, 0.0);
      for (int i = 0; i < 4; ++i) rgba[p * 4 + std::size_t(i)] = float(c[i]);
    }
  });
  Image image = warp_base_plane_by_rows(f, camera, rgba.data(), 4, threads);
  if (counters) {
    std::size_t total = 0, groups_skipped = 0;
    for (std::size_t c = 0; c < chunks; ++c) total += processed[c], groups_skipped += skipped_groups[c];
    (*counters)["voxels_stored"] = double(voxels.size());
    (*counters)["voxels_processed"] = double(total);
    (*counters)["groups"] = double(groups.size());
    (*counters)["groups_skipped"] = double(groups_skipped);
    (*counters)["voxels_skipped_fraction"] = voxels.empty() ? 0.0 : 1.0 - double(total) / double(voxels.size());
  }
  return image;
}

}  // namespace fcv::shearwarp
