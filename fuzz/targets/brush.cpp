// Parcoords brush files (core/brush.h load_brushes) over a fixed small table: the cars columns
// (MPG with a missing value), generic x0..x3 and a, b, c, and a text column. When the document
// has "axes" or "mapping", the view comes from parse_axis_view on the same document (the scene's
// view fields), else every numeric column in order. The DOI of every row by the reference and
// the blocked evaluator must be in [0, 1] and agree bit for bit.
#include "common/fuzz_io.h"
#include "core/brush.h"
#include "core/json_fields.h"

#include <cmath>
#include <cstring>

namespace {

fcv::Table make_table() {
  using fcv::Column;
  fcv::Table t;
  t.name = "fuzz";
  const double nan = std::nan("");
  auto col = [&](const char* name, std::vector<double> v) {
    Column c;
    c.name = name;
    c.values = std::move(v);
    t.columns.push_back(std::move(c));
  };
  col("Miles_per_Gallon", {18, 15, nan, 16, 17, 33.5, 44, 9});
  col("Cylinders", {8, 8, 8, 4, 6, 4, 4, 8});
  col("Displacement", {307, 350, 318, 97, 250, 98, 91, 455});
  col("Horsepower", {130, 165, 150, 88, 100, nan, 67, 230});
  col("Weight_in_lbs", {3504, 3693, 3436, 2130, 3329, 2045, 1850, 4425});
  col("Acceleration", {12, 11.5, 11, 14.5, 15.5, 18.5, 19.6, 10});
  col("Year", {70, 70, 70, 71, 71, 82, 80, 70});
  col("x0", {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 1});
  col("x1", {1, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0});
  col("x2", {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5});  // zero range
  col("x3", {-1e300, 1e300, 0, 1, 2, 3, 4, 5});
  col("a", {1, 2, 3, 4, 5, 6, 7, 8});
  col("b", {8, 7, 6, 5, 4, 3, 2, 1});
  col("c", {0, 1, 0, 1, 0, 1, 0, 1});
  Column name;
  name.name = "Name";
  name.numeric = false;
  name.text = {"a", "b", "c", "d", "e", "f", "g", "h"};
  t.columns.push_back(std::move(name));
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  static const Table table = make_table();
  const auto path = fuzz::write_input("in.brushes.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] {
    const nlohmann::json doc = read_json_file(path);
    const bool has_view = doc.is_object() && (doc.contains("axes") || doc.contains("mapping"));
    const AxisView view = has_view ? parse_axis_view(JsonFields(doc, path.string()), table) : default_axis_view(table);
    const BrushSet b = load_brushes(path, table, view);
    if (b.nodes.empty() || b.result < 0 || b.result >= int(b.nodes.size())) {
      std::fprintf(stderr, "fcv-fuzz: load_brushes returned no result brush\n");
      std::abort();
    }
    const std::vector<double> blocked = brush_doi(b, table, view, 1);
    for (std::size_t r = 0; r < table.rows(); ++r) {
      const double d = brush_doi_of_row(b, b.result, table, view, r);
      if (!(d >= 0 && d <= 1) || std::memcmp(&d, &blocked[r], sizeof d) != 0) {
        std::fprintf(stderr, "fcv-fuzz: row %zu: DOI %.17g (reference) vs %.17g (blocked), expected equal and in [0, 1]\n", r, d, blocked[r]);
        std::abort();
      }
    }
  });
  return 0;
}
