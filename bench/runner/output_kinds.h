// The output kinds a variant's frame can hold (core/registry.h RenderOutput) and, once for each,
// its error metrics against the reference's output of the same kind. A record names the kind it
// was compared on ("output"), each metric's unit and direction ("metrics") and the metric that
// judges error growth and speed-versus-error fronts ("primary_metric"), so `fcv compare` and the
// report read them from the record instead of guessing from the technique.
//
//   image      premultiplied linear RGB over black (core/metrics.h): rmse, psnr_db, ssim, max_abs
//   field      values at sample points, relative to the reference's value range: rms_rel, max_rel,
//              mean_rel; rmse and max_abs in the field's units
//   rows       one value per row (a DOI column): rmse, max_abs, mean_abs, mismatch_fraction
//              (rows differing by more than 1e-6)
//   polylines  mean_distance and hausdorff between the two sets of lines (each vertex to the
//              nearest segment of the other set, both ways), line_count_rel; an empty set is an
//              output when the variant reports the counter `lines` (streamlines with no seeds)
//   boxes      boxes paired by id: mean_displacement, max_displacement of their centres
//   grid       a mesh resampled to voxels (core/voxel_grid.h): cell_mismatch_fraction (voxels whose
//              cell differs, away from the reference's face ties), tie_mismatch_fraction (differing
//              at ties: a convention), tie_fraction; array_max_abs and array_rmse over the arrays
//              paired by name, at voxels inside the mesh in both
#pragma once
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace fcv {

struct MetricInfo {
  std::string name;
  std::string unit;           // "dB", "px", "" (dimensionless), "world", "value"
  bool higher_is_better = false;
  bool db_scale = false;      // a logarithmic metric: growth is 10^(Δ/20)
  double cap = 0;             // db_scale: values beyond this count as this (identical outputs)
  nlohmann::json to_json() const;
};

// Non-finite values in one output: how many, and where the first is ("pixel (3, 7) channel G").
struct NonFinite {
  std::size_t count = 0;
  std::string first;
  nlohmann::json to_json() const { return {{"count", count}, {"first", first}}; }
};
// The budget violation of `count` non-finite values ("2 non-finite output values (first: ...)").
std::string nonfinite_violation(std::size_t count, const std::string& first);

struct OutputKind {
  std::string name;
  std::string primary_metric;
  std::vector<MetricInfo> metrics;
  std::function<bool(const RenderOutput&)> present;
  std::function<NonFinite(const RenderOutput&)> nonfinite;
  // The metric values (a JSON object keyed by metric name). Throws InputError when the outputs
  // cannot be compared (sizes or counts differ), naming what differs.
  std::function<nlohmann::json(const RenderOutput& reference, const RenderOutput& test)> error;
};

// Every kind, in the order a mode without a declared output list tries them.
const std::vector<OutputKind>& output_kinds();
const OutputKind* find_output_kind(const std::string& name);

// The kinds an output holds, in output_kinds() order.
std::vector<const OutputKind*> kinds_present(const RenderOutput& out);
// Non-finite values over every kind the output holds.
NonFinite nonfinite_values(const RenderOutput& out);

// PSNR as written to JSON for identical images (+inf).
constexpr double kPsnrIdentical = 999;

}  // namespace fcv
