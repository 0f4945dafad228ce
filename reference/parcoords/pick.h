// Detail on demand (TECHNIQUES.md §4): the polyline nearest a pixel, with all its values.
#pragma once
#include "reference/parcoords/parcoords_scene.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>

namespace fcv::parcoords {

struct Pick {
  std::size_t row = 0;
  double distance = 0;  // pixels, from the pixel centre to the row's segment in that gap
  double doi = 0;
  int gap = 0;
};

// The row whose segment in the gap under pixel column x (the nearest gap outside the axes) is
// nearest the centre of pixel (x, y); ties go to the line drawn last (over blending's top line:
// higher DOI, then higher row). Rows with a NaN end in that gap are skipped; nullopt if none.
std::optional<Pick> pick_row(const ParcoordsScene& s, const std::vector<double>& doi, int x, int y);

// {"row", "distance_px", "doi", "gap": [left axis, right axis], "values": {column: value or text}}
// (a missing numeric cell is null).
nlohmann::json pick_json(const ParcoordsScene& s, const Pick& p);

}  // namespace fcv::parcoords
