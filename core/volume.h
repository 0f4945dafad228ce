// Scalar and label volumes: fcv's own types that every reader lands in.
#pragma once
#include "core/grid.h"

#include <array>
#include <string>
#include <vector>

namespace fcv {

// The value type the data had on disk; values are held as float in memory (exact for every
// 8- and 16-bit integer type; 32-bit integers above 2^24 and doubles are rounded).
enum class ValueType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

const char* to_string(ValueType t);
std::size_t byte_size(ValueType t);
bool is_floating(ValueType t);

struct Volume {
  std::string name;
  Grid grid;
  ValueType source_type = ValueType::Float32;
  std::vector<float> values;  // x fastest: values[grid.index(i,j,k)]
  std::array<double, 2> range{0, 0};

  float at(int i, int j, int k) const { return values[grid.index(i, j, k)]; }
  // Recomputes `range` from `values`.
  void update_range();
  std::size_t bytes() const { return values.size() * sizeof(float); }
};

// One integer label per voxel (0 = background unless a scene says otherwise).
struct LabelVolume {
  std::string name;
  Grid grid;
  ValueType source_type = ValueType::UInt8;
  std::vector<std::uint16_t> labels;

  std::uint16_t at(int i, int j, int k) const { return labels[grid.index(i, j, k)]; }
  // Sorted distinct labels present, with their voxel counts.
  std::vector<std::pair<std::uint16_t, std::size_t>> histogram() const;
};

// Builds a label volume by value ranges (threshold segmentation): voxel gets label n+1 for the
// first range [lo, hi] (inclusive) containing its value, 0 if none.
LabelVolume threshold_labels(const Volume& volume, const std::vector<std::array<double, 2>>& ranges);

// Converts a volume of integral values into labels; fails (InputError naming `where`) if a value
// is negative, fractional or above 65535.
LabelVolume to_labels(const Volume& volume, const std::string& where);

}  // namespace fcv
