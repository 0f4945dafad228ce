#include "core/table.h"

namespace fcv {

const Column* Table::find(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

std::size_t Table::bytes() const {
  std::size_t b = 0;
  for (const auto& c : columns) {
    b += c.values.size() * sizeof(double);
    for (const auto& s : c.text) b += s.size();
  }
  return b;
}

}  // namespace fcv
