#include "bench/runner/output_kinds.h"

#include "core/error.h"
#include "core/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace fcv {

nlohmann::json MetricInfo::to_json() const {
  nlohmann::json j = {{"unit", unit}, {"better", higher_is_better ? "higher" : "lower"}, {"scale", db_scale ? "db" : "linear"}};
  if (db_scale) j["cap"] = cap;
  return j;
}

namespace {

// PSNR beyond this counts as equal when error growth is judged (identical images: 999 dB).
constexpr double kPsnrCeiling = 100;

// A maximum that keeps NaN (std::max(x, NaN) returns x).
double max_keep_nan(double a, double b) { return std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b); }

std::string str(std::size_t n) { return std::to_string(n); }

NonFinite count_values(const std::vector<double>& v, const char* what) {
  NonFinite nf;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]) && nf.count++ == 0) nf.first = std::string(what) + " " + str(i);
  return nf;
}

void add(NonFinite& total, const NonFinite& part) {
  if (part.count && !total.count) total.first = part.first;
  total.count += part.count;
}

// ---- image

NonFinite image_nonfinite(const RenderOutput& o) {
  NonFinite nf;
  const Image& im = o.image;
  static const char* channel = "RGBA";
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    if (!std::isfinite(im.pixels[i]) && nf.count++ == 0) {
      const std::size_t p = i / 4;
      nf.first = "pixel (" + str(p % std::size_t(im.width)) + ", " + str(p / std::size_t(im.width)) + ") channel " + channel[i % 4];
    }
  return nf;
}

nlohmann::json image_error(const RenderOutput& reference, const RenderOutput& test) {
  if (test.image.pixels.empty()) throw InputError("error: the variant produced no image");
  if (reference.image.width != test.image.width || reference.image.height != test.image.height)
    throw InputError("error: the variant's image is " + str(test.image.width) + "x" + str(test.image.height) +
                     ", the reference's " + str(reference.image.width) + "x" + str(reference.image.height));
  const ImageError e = compare_images(reference.image, test.image);
  // +inf (identical) is written as 999; NaN stays NaN (written as null) and fails every budget.
  const double psnr = std::isinf(e.psnr_db) && e.psnr_db > 0 ? kPsnrIdentical : e.psnr_db;
  return {{"rmse", e.rmse}, {"psnr_db", psnr}, {"ssim", e.ssim}, {"max_abs", e.max_abs}};
}

// ---- values per sample point (field) or per row (rows)

struct Differences {
  double lo = INFINITY, hi = -INFINITY, rmse = 0, mean_abs = 0, max_abs = 0;
  std::size_t mismatches = 0;
};

Differences differences(const std::vector<double>& reference, const std::vector<double>& test, const char* what) {
  if (reference.size() != test.size())
    throw InputError(std::string(what) + " error: the variant produced " + str(test.size()) + " values, the reference " + str(reference.size()));
  Differences d;
  double sum_sq = 0, sum_abs = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    d.lo = std::min(d.lo, reference[i]);
    d.hi = std::max(d.hi, reference[i]);
    const double e = std::abs(test[i] - reference[i]);
    sum_sq += e * e;
    sum_abs += e;
    d.max_abs = max_keep_nan(d.max_abs, e);
    if (!(e <= 1e-6)) ++d.mismatches;  // NaN counts as a mismatch
  }
  const double n = double(std::max<std::size_t>(reference.size(), 1));
  d.rmse = std::sqrt(sum_sq / n);
  d.mean_abs = sum_abs / n;
  return d;
}

nlohmann::json field_error(const RenderOutput& reference, const RenderOutput& test) {
  const Differences d = differences(reference.field, test.field, "field");
  const double range = d.hi > d.lo ? d.hi - d.lo : 1.0;
  return {{"rms_rel", d.rmse / range}, {"max_rel", d.max_abs / range}, {"mean_rel", d.mean_abs / range},
          {"rmse", d.rmse}, {"max_abs", d.max_abs}};
}

nlohmann::json rows_error(const RenderOutput& reference, const RenderOutput& test) {
  const Differences d = differences(reference.rows, test.rows, "rows");
  return {{"rmse", d.rmse}, {"max_abs", d.max_abs}, {"mean_abs", d.mean_abs},
          {"mismatch_fraction", reference.rows.empty() ? 0.0 : double(d.mismatches) / double(reference.rows.size())}};
}

// ---- polylines

using P3 = std::array<double, 3>;

double point_segment_distance(const P3& p, const P3& a, const P3& b) {
  P3 ab{}, ap{};
  double len2 = 0, dot = 0;
  for (int k = 0; k < 3; ++k) {
    ab[k] = b[k] - a[k];
    ap[k] = p[k] - a[k];
    len2 += ab[k] * ab[k];
    dot += ab[k] * ap[k];
  }
  const double t = len2 > 0 ? std::clamp(dot / len2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (ap[k] - t * ab[k]) * (ap[k] - t * ab[k]);
  return std::sqrt(d2);
}

// Distance from p to the nearest segment (or lone point) of `lines`. O(segments): the line sets
// compared here are reference-sized (thousands of vertices); a spatial index pays only beyond.
double distance_to_lines(const P3& p, const std::vector<Polyline>& lines) {
  double best = INFINITY;
  for (const auto& l : lines) {
    if (l.points.size() == 1) best = std::min(best, point_segment_distance(p, l.points[0], l.points[0]));
    for (std::size_t i = 1; i < l.points.size(); ++i) best = std::min(best, point_segment_distance(p, l.points[i - 1], l.points[i]));
  }
  return best;
}

nlohmann::json polylines_error(const RenderOutput& reference, const RenderOutput& test) {
  double sum = 0, hausdorff = 0;
  std::size_t n = 0;
  auto one_way = [&](const std::vector<Polyline>& from, const std::vector<Polyline>& to) {
    for (const auto& l : from)
      for (const auto& p : l.points) {
        const double d = distance_to_lines(p, to);
        sum += d;
        hausdorff = max_keep_nan(hausdorff, d);
        ++n;
      }
  };
  one_way(test.polylines, reference.polylines);
  one_way(reference.polylines, test.polylines);
  const double count_rel = std::abs(double(test.polylines.size()) - double(reference.polylines.size())) /
                           double(std::max<std::size_t>(reference.polylines.size(), 1));
  return {{"mean_distance", n ? sum / double(n) : 0.0}, {"hausdorff", hausdorff}, {"line_count_rel", count_rel}};
}

NonFinite polylines_nonfinite(const RenderOutput& o) {
  NonFinite nf;
  for (std::size_t l = 0; l < o.polylines.size(); ++l)
    for (std::size_t p = 0; p < o.polylines[l].points.size(); ++p)
      for (double x : o.polylines[l].points[p])
        if (!std::isfinite(x) && nf.count++ == 0) nf.first = "line " + str(l) + " point " + str(p);
  return nf;
}

// ---- boxes

nlohmann::json boxes_error(const RenderOutput& reference, const RenderOutput& test) {
  std::map<std::string, const Box*> by_id;
  for (const auto& b : test.boxes) by_id[b.id] = &b;
  if (reference.boxes.size() != test.boxes.size() || by_id.size() != test.boxes.size())
    throw InputError("boxes error: the variant laid out " + str(test.boxes.size()) + " boxes (" + str(by_id.size()) +
                     " distinct ids), the reference " + str(reference.boxes.size()));
  double sum = 0, worst = 0;
  for (const auto& r : reference.boxes) {
    auto it = by_id.find(r.id);
    if (it == by_id.end()) throw InputError("boxes error: the variant has no box '" + r.id + "'");
    const auto a = r.centre(), b = it->second->centre();
    const double d = std::hypot(a[0] - b[0], a[1] - b[1]);
    sum += d;
    worst = max_keep_nan(worst, d);
  }
  return {{"mean_displacement", reference.boxes.empty() ? 0.0 : sum / double(reference.boxes.size())}, {"max_displacement", worst}};
}

NonFinite boxes_nonfinite(const RenderOutput& o) {
  NonFinite nf;
  for (const auto& b : o.boxes)
    for (double x : {b.x0, b.y0, b.x1, b.y1})
      if (!std::isfinite(x) && nf.count++ == 0) nf.first = "box '" + b.id + "'";
  return nf;
}

// ---- grid

NonFinite grid_nonfinite(const RenderOutput& o) {
  NonFinite nf;
  for (const auto& a : o.grid.arrays)
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      const std::size_t voxel = i / std::size_t(std::max(a.components, 1));
      const bool outside = voxel < o.grid.cell.size() && o.grid.cell[voxel] == kOutsideCell;
      if (!std::isfinite(a.values[i]) && !outside && nf.count++ == 0) nf.first = "array '" + a.name + "' voxel " + str(voxel);
    }
  return nf;
}

// Cells per voxel: mismatches away from ties (the error) and at ties (a convention, counted
// apart); arrays paired by name: the largest and the RMS difference over voxels inside both.
nlohmann::json grid_error(const RenderOutput& reference, const RenderOutput& test) {
  const VoxelGrid& r = reference.grid;
  const VoxelGrid& t = test.grid;
  if (r.dims != t.dims)
    throw InputError("grid error: the variant's grid is " + str(std::size_t(t.dims[0])) + "x" + str(std::size_t(t.dims[1])) + "x" +
                     str(std::size_t(t.dims[2])) + ", the reference's " + str(std::size_t(r.dims[0])) + "x" +
                     str(std::size_t(r.dims[1])) + "x" + str(std::size_t(r.dims[2])));
  if (r.cell.size() != t.cell.size()) throw InputError("grid error: the variant's grid has no cell per voxel");
  const bool ties = r.tie.size() == r.cell.size();
  std::size_t off_tie = 0, at_tie = 0, tie_voxels = 0;
  for (std::size_t v = 0; v < r.cell.size(); ++v) {
    const bool tie = ties && r.tie[v];
    tie_voxels += tie;
    if (r.cell[v] != t.cell[v]) ++(tie ? at_tie : off_tie);
  }
  double worst = 0, sum_sq = 0;
  std::size_t n = 0;
  for (const auto& ra : r.arrays) {
    const GridArray* ta = t.find(ra.name);
    if (!ta || ta->values.size() != ra.values.size() || ta->components != ra.components)
      throw InputError("grid error: the variant's grid has no array '" + ra.name + "' of the reference's size");
    const std::size_t k = std::size_t(std::max(ra.components, 1));
    for (std::size_t i = 0; i < ra.values.size(); ++i) {
      const std::size_t voxel = i / k;
      if (r.cell[voxel] == kOutsideCell || t.cell[voxel] == kOutsideCell) continue;
      const double d = std::abs(double(ra.values[i]) - double(ta->values[i]));
      worst = max_keep_nan(worst, d);
      sum_sq += d * d;
      ++n;
    }
  }
  const double voxels = double(std::max<std::size_t>(r.cell.size(), 1));
  return {{"cell_mismatch_fraction", double(off_tie) / voxels},
          {"tie_mismatch_fraction", double(at_tie) / voxels},
          {"tie_fraction", double(tie_voxels) / voxels},
          {"array_max_abs", worst},
          {"array_rmse", n ? std::sqrt(sum_sq / double(n)) : 0.0}};
}

std::vector<OutputKind> make_kinds() {
  const MetricInfo psnr{"psnr_db", "dB", true, true, kPsnrCeiling};
  auto lower = [](const char* name, const char* unit) { return MetricInfo{name, unit, false, false, 0}; };
  return {
      {"field", "rms_rel",
       {lower("rms_rel", ""), lower("max_rel", ""), lower("mean_rel", ""), lower("rmse", "value"), lower("max_abs", "value")},
       [](const RenderOutput& o) { return !o.field.empty(); },
       [](const RenderOutput& o) { return count_values(o.field, "value"); }, field_error},
      {"image", "psnr_db",
       {psnr, lower("rmse", ""), MetricInfo{"ssim", "", true, false, 0}, lower("max_abs", "")},
       [](const RenderOutput& o) { return !o.image.pixels.empty(); }, image_nonfinite, image_error},
      {"rows", "rmse",
       {lower("rmse", "value"), lower("max_abs", "value"), lower("mean_abs", "value"), lower("mismatch_fraction", "")},
       [](const RenderOutput& o) { return !o.rows.empty(); },
       [](const RenderOutput& o) { return count_values(o.rows, "row"); }, rows_error},
      {"polylines", "mean_distance",
       {lower("mean_distance", "world"), lower("hausdorff", "world"), lower("line_count_rel", "")},
       // an empty set is an output too when the variant counts its lines (no seeds: DOI = 1 nowhere)
       [](const RenderOutput& o) { return !o.polylines.empty() || o.counters.count("lines") > 0; }, polylines_nonfinite,
       polylines_error},
      {"boxes", "mean_displacement",
       {lower("mean_displacement", "px"), lower("max_displacement", "px")},
       [](const RenderOutput& o) { return !o.boxes.empty(); }, boxes_nonfinite, boxes_error},
      {"grid", "cell_mismatch_fraction",
       {lower("cell_mismatch_fraction", ""), lower("tie_mismatch_fraction", ""), lower("tie_fraction", ""),
        lower("array_max_abs", "value"), lower("array_rmse", "value")},
       [](const RenderOutput& o) { return !o.grid.cell.empty(); }, grid_nonfinite, grid_error},
  };
}

}  // namespace

const std::vector<OutputKind>& output_kinds() {
  static const std::vector<OutputKind> kinds = make_kinds();
  return kinds;
}

const OutputKind* find_output_kind(const std::string& name) {
  for (const auto& k : output_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<const OutputKind*> kinds_present(const RenderOutput& out) {
  std::vector<const OutputKind*> v;
  for (const auto& k : output_kinds())
    if (k.present(out)) v.push_back(&k);
  return v;
}

std::string nonfinite_violation(std::size_t count, const std::string& first) {
  return std::to_string(count) + " non-finite output values (first: " + first + ")";
}

NonFinite nonfinite_values(const RenderOutput& out) {
  NonFinite total;
  for (const auto* k : kinds_present(out)) add(total, k->nonfinite(out));
  return total;
}

}  // namespace fcv
