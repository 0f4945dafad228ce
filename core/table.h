// A table with named columns (parallel coordinates, scatterplots): numeric or text columns.
#pragma once
#include <string>
#include <vector>

namespace fcv {

struct Column {
  std::string name;
  bool numeric = true;
  std::vector<double> values;     // numeric columns; NaN marks a missing value (e.g. cars' empty MPG)
  std::vector<std::string> text;  // text columns
  std::size_t size() const { return numeric ? values.size() : text.size(); }
};

struct Table {
  std::string name;
  std::vector<Column> columns;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  const Column* find(const std::string& name) const;
  std::size_t bytes() const;
};

}  // namespace fcv
