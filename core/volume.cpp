#include "core/volume.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace fcv {

const char* to_string(ValueType t) {
  switch (t) {
    case ValueType::UInt8: return "uint8";
    case ValueType::Int8: return "int8";
    case ValueType::UInt16: return "uint16";
    case ValueType::Int16: return "int16";
    case ValueType::UInt32: return "uint32";
    case ValueType::Int32: return "int32";
    case ValueType::Float32: return "float32";
    case ValueType::Float64: return "float64";
  }
  return "?";
}

std::size_t byte_size(ValueType t) {
  switch (t) {
    case ValueType::UInt8: case ValueType::Int8: return 1;
    case ValueType::UInt16: case ValueType::Int16: return 2;
    case ValueType::UInt32: case ValueType::Int32: case ValueType::Float32: return 4;
    case ValueType::Float64: return 8;
  }
  return 0;
}

bool is_floating(ValueType t) { return t == ValueType::Float32 || t == ValueType::Float64; }

void Volume::update_range() {
  if (values.empty()) {
    range = {0, 0};
    return;
  }
  auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  range = {double(*lo), double(*hi)};
}

std::vector<std::pair<std::uint16_t, std::size_t>> LabelVolume::histogram() const {
  std::map<std::uint16_t, std::size_t> counts;
  for (auto l : labels) ++counts[l];
  return {counts.begin(), counts.end()};
}

LabelVolume threshold_labels(const Volume& volume, const std::vector<std::array<double, 2>>& ranges) {
  LabelVolume out;
  out.name = volume.name + "-threshold";
  out.grid = volume.grid;
  out.labels.resize(volume.values.size(), 0);
  for (std::size_t i = 0; i < volume.values.size(); ++i) {
    const double v = volume.values[i];
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      if (v >= ranges[r][0] && v <= ranges[r][1]) {
        out.labels[i] = std::uint16_t(r + 1);
        break;
      }
    }
  }
  return out;
}

LabelVolume to_labels(const Volume& volume, const std::string& where) {
  LabelVolume out;
  out.name = volume.name;
  out.grid = volume.grid;
  out.source_type = volume.source_type;
  out.labels.resize(volume.values.size());
  for (std::size_t i = 0; i < volume.values.size(); ++i) {
    const float v = volume.values[i];
    if (!(v >= 0.0f) || v > 65535.0f || std::floor(v) != v) {
      fail_input(where, "label volume value " + std::to_string(v) + " at voxel " + std::to_string(i) +
                            " is not an integer label in [0, 65535]");
    }
    out.labels[i] = std::uint16_t(v);
  }
  return out;
}

}  // namespace fcv
