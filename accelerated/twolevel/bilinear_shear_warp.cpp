#include "accelerated/twolevel/bilinear_shear_warp.h"

#include "core/parallel.h"
#include "reference/twolevel/representative.h"

#include <algorithm>
#include <cmath>

namespace fcv::shearwarp {

SliceSample SliceSample::at(const Grid& grid, const AxisFrame& frame, int depth, double column, double row) {
  const int columns = grid.dims[std::size_t(frame.column)], rows = grid.dims[std::size_t(frame.row)];
  column = std::clamp(column, 0.0, double(columns - 1));
  row = std::clamp(row, 0.0, double(rows - 1));
  SliceSample s;
  s.depth = depth;
  s.column[0] = std::min(int(column), columns - 1);
  s.row[0] = std::min(int(row), rows - 1);
  s.column[1] = std::min(s.column[0] + 1, columns - 1);
  s.row[1] = std::min(s.row[0] + 1, rows - 1);
  const double fc = column - s.column[0], fr = row - s.row[0];
  s.weight[0] = (1 - fc) * (1 - fr);
  s.weight[1] = fc * (1 - fr);
  s.weight[2] = (1 - fc) * fr;
  s.weight[3] = fc * fr;
  for (int corner = 0; corner < 4; ++corner)
    s.index[corner] = (std::size_t(depth) * std::size_t(rows) + std::size_t(s.row[corner >> 1])) * std::size_t(columns) +
                      std::size_t(s.column[corner & 1]);
  return s;
}

SliceMajorFields::SliceMajorFields(const BoundScene& scene, int axis, int threads) : frame(AxisFrame::of(axis)) {
  const Grid& grid = scene.grid();
  const int depths = grid.dims[std::size_t(frame.axis)], rows = grid.dims[std::size_t(frame.row)];
  const int columns = grid.dims[std::size_t(frame.column)];
  const bool gradients = !scene.gradients.g.empty();
  value.resize(grid.voxel_count());
  if (gradients) gradient.resize(grid.voxel_count());
  parallel_for(0, std::size_t(depths), threads, [&](std::size_t d) {
    std::size_t at = d * std::size_t(rows) * std::size_t(columns);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < columns; ++c, ++at) {
        const auto p = frame.index(c, r, int(d));
        const std::size_t v = grid.index(p[0], p[1], p[2]);
        value[at] = scene.volume->values[v];
        if (gradients) gradient[at] = scene.gradients.g[v];
      }
  });
}

DirectionLookup::DirectionLookup(const DirectionCode& code) : table_(std::size_t(kCells) * kCells), zero_(code.zero()) {
  // Cell (i, j) of the square is the point (u, v) = (s + t - 1, s - t) of the diamond
  // |u| + |v| <= 1, s and t its centre in [0, 1]; the direction (u, v, 1 - |u| - |v|).
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const double s = (i + 0.5) / kCells, t = (j + 0.5) / kCells;
      const double u = s + t - 1, v = s - t;
      table_[std::size_t(i) * kCells + std::size_t(j)] =
          code.encode(Eigen::Vector3f(float(u), float(v), float(1 - std::abs(u) - std::abs(v))));
    }
}

Eigen::Vector2d resampling_position(const Factorization::Slice& slice, bool perspective, int column, int row) {
  // The pixel the voxel projects onto (shear_warp.h), mapped back into the slice: base-plane
  // position = scale * slice position + offset.
  const int x = base_column(slice, perspective, column), y = base_row(slice, perspective, row);
  return {(x - slice.column_offset) / slice.scale, (y - slice.row_offset) / slice.scale};
}

BilinearShearWarpRenderer::BilinearShearWarpRenderer(const BoundScene& scene, int threads, int gradient_bits,
                                                     ShearWarpOptions options)
    : scene_(&scene),
      lists_(scene, threads, gradient_bits),
      fields_{SliceMajorFields(scene, 0, threads), SliceMajorFields(scene, 1, threads), SliceMajorFields(scene, 2, threads)},
      directions_(lists_.code()),
      renderer_(scene, lists_, options) {}

std::size_t BilinearShearWarpRenderer::bytes() const {
  return lists_.bytes() + fields_[0].bytes() + fields_[1].bytes() + fields_[2].bytes();
}

Image BilinearShearWarpRenderer::render(const Camera& camera, int threads, std::map<std::string, double>* counters) {
  const std::size_t resampled = resample(factorize(camera, scene_->grid()), threads);
  Image image = renderer_.render(camera, threads, counters);
  if (counters) (*counters)["voxels_resampled"] = double(resampled);
  return image;
}

std::size_t BilinearShearWarpRenderer::resample(const Factorization& f, int threads) {
  const BoundScene& b = *scene_;
  const Grid& grid = b.grid();
  RenderList& list = lists_.mutable_list(f.frame.axis);
  const SliceMajorFields& fields = fields_[std::size_t(f.frame.axis)];
  const float* values = fields.value.data();
  const Eigen::Vector3f* gradients = fields.gradient.empty() ? nullptr : fields.gradient.data();
  std::vector<std::size_t> counts(list.entries.size(), 0);

  parallel_for(0, list.entries.size(), threads, [&](std::size_t e) {
    const RenderListEntry& entry = list.entries[e];
    const Factorization::Slice& slice = f.slices[std::size_t(entry.depth)];
    for (const StyleRun& run : entry.runs) {
      const ObjectStyle& style = b.scene.styles[std::size_t(run.style)];
      if (!style.visible) continue;  // drawn by nobody: its place in the segment order only
      counts[e] += run.end - run.begin;
      for (std::uint32_t n = run.begin; n < run.end; ++n) {
        ListVoxel& v = list.voxels[n];
        const Eigen::Vector2d p = resampling_position(slice, f.perspective, v.column, v.row);
        const SliceSample at = SliceSample::at(grid, list.frame, entry.depth, p.x(), p.y());
        if (style.voxel_colours) {
          // TwoLevelRayCaster::voxel_colour: premultiplied colours of the voxel's own label, the
          // others transparent; the lists keep the straight colour (voxel_lists.h).
          const auto own = f.frame.index(v.column, v.row, entry.depth);
          const std::uint16_t label = b.labels.labels[grid.index(own[0], own[1], own[2])];
          Rgba sum = Rgba::Zero();
          for (int corner = 0; corner < 4; ++corner) {
            const std::size_t index = at.grid_index(grid, list.frame, corner);
            if (at.weight[corner] == 0 || b.labels.labels[index] != label) continue;
            const Eigen::Vector4d c = (*b.voxel_colours)[index].cast<double>();
            sum += at.weight[corner] * premultiplied(c.head<3>(), c[3]);
          }
          v.sample = {0, 0, 0, 0};
          if (sum[3] > 0)
            v.sample = {float(sum[0] / sum[3]), float(sum[1] / sum[3]), float(sum[2] / sum[3]), float(sum[3])};
          continue;
        }
        v.value = float(at.of(values));
        Eigen::Vector3f gradient = Eigen::Vector3f::Zero();
        if (gradients) {
          gradient = at.of(gradients);
          v.normal = directions_.encode(gradient);
        }
        const double magnitude = gradient.cast<double>().norm();
        // The modulation of the interpolated gradient magnitude or distance, as the reference
        // modulates at a continuous position (TwoLevelRayCaster::modulation).
        const double m = modulation_factor(
            style.modulation, [&] { return magnitude; },
            [&](std::uint16_t label) { return at.of_grid(grid, list.frame, b.distances.at(label).values.data()); });
        // The classification of VoxelLists::classify, of the resampled quantities; contour
        // level lines at the resampling position.
        Eigen::Vector3d p_index;
        p_index[f.frame.axis] = entry.depth;
        p_index[f.frame.column] = std::clamp(p.x(), 0.0, double(grid.dims[std::size_t(f.frame.column)] - 1));
        p_index[f.frame.row] = std::clamp(p.y(), 0.0, double(grid.dims[std::size_t(f.frame.row)] - 1));
        v.sample = classify_sample(style, v.value, magnitude, m, p_index);
      }
    }
  });
  std::size_t total = 0;
  for (std::size_t n : counts) total += n;
  return total;
}

}  // namespace fcv::shearwarp
