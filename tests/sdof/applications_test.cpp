// The SDOF applications (reference/sdof/*_app.cpp) on small inputs: object counts and the
// relevances worked out by hand (the chess tutor's threatening and covering pieces, the files
// changed on the reference day, linear ages), the scatterplot's relevances against core/brush
// evaluating the same brush file, exact coverage (a map polygon with a hole and a point disc:
// their layers' alpha sums are their areas), the volume's objects with their depths, text
// layers, and bad input naming the file and field (a listing row without a date, GeoJSON that
// does not parse, a feature without geometry, an unknown column, an unreadable FEN).
#include "core/brush.h"
#include "datasets/registry.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/chess.h"
#include "core/text_layer.h"
#include "tests/common/input_error.h"
#include "tests/common/test_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace fcv::test::sdof_apps {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kScenes = fs::path(FCV_SOURCE_ROOT) / "scenes" / "sdof";
constexpr const char* kKnightE3 = sdof::chess::kKnightOnE3Fen;

sdof::Frame build(json scene, const fs::path& file) {
  scene["technique"] = "sdof";
  if (!scene.contains("dataset")) scene["dataset"] = "none";
  return sdof::build_application(Scene::parse(scene, file), 1);
}

std::map<std::string, double> relevance_by_name(const sdof::Frame& f) {
  std::map<std::string, double> out;
  for (const auto& o : f.objects) out[o.name] = o.relevance;
  return out;
}

double alpha_sum(const Image& image) {
  double s = 0;
  for (std::size_t i = 3; i < image.pixels.size(); i += 4) s += image.pixels[i];
  return s;
}

TEST(SdofApplications, Registered) {
  const auto names = sdof::application_names();
  for (const char* n : {"chess", "files", "map", "scatterplot", "volume"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(SdofApplications, TextLayerIsPremultipliedAndHasTheChessGlyphs) {
  const TextLayer a = render_text_layer("A", 20, {1.0f, 0.5f, 0.0f, 0.8f});
  ASSERT_GT(a.layer.width, 0);
  EXPECT_LT(a.dy, 0);  // above the baseline
  double max_alpha = 0;
  for (int y = 0; y < a.layer.height; ++y)
    for (int x = 0; x < a.layer.width; ++x) {
      const float* p = a.layer.at(x, y);
      EXPECT_NEAR(p[0], p[3] / 0.8f * 0.8f, 1e-6);
      EXPECT_NEAR(p[1], 0.5f * p[3], 1e-6);
      EXPECT_EQ(p[2], 0.0f);
      max_alpha = std::max(max_alpha, double(p[3]));
    }
  EXPECT_NEAR(max_alpha, 0.8, 1e-6);
  // two different chess symbols draw different shapes (not the font's .notdef box twice)
  const TextLayer king = render_text_layer("\u265A", 40, {0, 0, 0, 1}), pawn = render_text_layer("\u265F", 40, {0, 0, 0, 1});
  ASSERT_GT(king.layer.width, 0);
  EXPECT_GT(std::abs(alpha_sum(king.layer) - alpha_sum(pawn.layer)), 1.0);
  EXPECT_TRUE(render_text_layer("", 20, {0, 0, 0, 1}).layer.pixels.empty());
  const std::string e = input_error([] { render_text_layer("x", 12, {0, 0, 0, 1}, "/nonexistent/font.ttf"); });
  EXPECT_NE(e.find("/nonexistent/font.ttf"), std::string::npos) << e;
}

TEST(SdofApplications, ExactDiscAndPolygonCoverage) {
  // a disc of radius 5.3 at a sub-pixel centre: its coverage sums to pi r^2 (exact in double,
  // stored per pixel in float: the sum's tolerance)
  constexpr double kFloatMaskSum = 1e-5;
  const sdof::draw::PixelBox box{0, 0, 20, 20};
  sdof::draw::Mask disc(box);
  sdof::draw::cover_disc(disc, 9.37, 10.81, 5.3);
  double s = 0;
  for (float c : disc.coverage) s += c;
  EXPECT_NEAR(s, std::numbers::pi * 5.3 * 5.3, kFloatMaskSum);
  // a square with a square hole in the same orientation (the hole is re-oriented): 64 - 9
  sdof::draw::Mask poly(box);
  sdof::draw::cover_polygon(poly, {{{2.25, 3.5}, {10.25, 3.5}, {10.25, 11.5}, {2.25, 11.5}}, {{4.5, 5.5}, {7.5, 5.5}, {7.5, 8.5}, {4.5, 8.5}}});
  s = 0;
  for (float c : poly.coverage) s += c;
  EXPECT_NEAR(s, 55.0, kFloatMaskSum);
  // a triangle: half of the 6 x 4 box, edges across many pixel columns
  sdof::draw::Mask tri(box);
  sdof::draw::cover_polygon(tri, {{{1.3, 1.1}, {7.3, 1.1}, {1.3, 5.1}}});
  s = 0;
  for (float c : tri.coverage) s += c;
  EXPECT_NEAR(s, 12.0, kFloatMaskSum);
  EXPECT_NEAR(tri.coverage[std::size_t(2) * 20 + 2], 1.0, 1e-12);  // inside
  EXPECT_EQ(tri.coverage[std::size_t(6) * 20 + 6], 0.0f);           // outside
}

// ---- chess ------------------------------------------------------------------------------
TEST(SdofApplications, ChessThreateningAndCovering) {
  const json scene = {{"application", "chess"}, {"image", {128, 128}}, {"fen", kKnightE3}, {"square", "e3"}, {"relation", "threatening"}};
  const sdof::Frame threat = build(scene, "chess.json");
  ASSERT_EQ(threat.objects.size(), 15u);  // the board and 14 pieces
  EXPECT_EQ(threat.objects.front().name, "board");
  const auto r = relevance_by_name(threat);
  for (const char* sharp : {"board", "N e3", "r e8", "b b6", "n d5", "p f4"}) EXPECT_EQ(r.at(sharp), 1.0) << sharp;
  for (const char* blurred : {"q a7", "k g8", "P d2", "P f2", "P g2", "P h2", "Q c1", "R e1", "K g1"}) EXPECT_EQ(r.at(blurred), 0.0) << blurred;
  json covering = scene;
  covering["relation"] = "covering";
  const auto c = relevance_by_name(build(covering, "chess.json"));
  for (const char* sharp : {"N e3", "P d2", "P f2", "R e1"}) EXPECT_EQ(c.at(sharp), 1.0) << sharp;
  for (const char* blurred : {"Q c1", "r e8", "b b6", "P g2", "K g1"}) EXPECT_EQ(c.at(blurred), 0.0) << blurred;
  for (const auto& o : threat.objects) EXPECT_GT(alpha_sum(o.layer), 10.0) << o.name;  // every piece drawn
}

TEST(SdofApplications, ChessBadInput) {
  const json scene = {{"application", "chess"}, {"image", {64, 64}}, {"fen", kKnightE3}, {"square", "e3"}, {"relation", "covering"}};
  json bad = scene;
  bad["fen"] = "4r1k1/q7/1b6/3n4/5p2/4N3/3P1PPP/2Q1R1K1 w - - 0";
  std::string e = input_error([&] { build(bad, "chess.json"); });
  EXPECT_NE(e.find("chess.json: fen"), std::string::npos) << e;
  bad["fen"] = "4r1k1/q7/1b6/3n4/5p2/4N3/3P1PPP/2Q1R1K1 w - e4 0 1";
  e = input_error([&] { build(bad, "chess.json"); });
  EXPECT_NE(e.find("chess.json: fen: FEN field 4 (en passant)"), std::string::npos) << e;
  bad = scene;
  bad["square"] = "e4";  // empty
  e = input_error([&] { build(bad, "chess.json"); });
  EXPECT_NE(e.find("chess.json: square: no piece on e4"), std::string::npos) << e;
  bad["square"] = "z9";
  EXPECT_NE(input_error([&] { build(bad, "chess.json"); }).find("square"), std::string::npos);
  bad = scene;
  bad["relation"] = "attacking";
  EXPECT_NE(input_error([&] { build(bad, "chess.json"); }).find("relation"), std::string::npos);
}

// ---- files ------------------------------------------------------------------------------
fs::path write_listing(const fs::path& dir, const std::string& rows) {
  const fs::path p = dir / "listing.csv";
  testing_files::write_file(p, "name,size,modified,type\n" + rows);
  return p;
}

TEST(SdofApplications, FilesTodayAndAge) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  write_listing(dir,
                "notes.txt,120,2024-05-02T08:00:00Z,\n"            // today
                "old.tar.gz,5000,2024-04-22T12:00:00Z,\n"          // 10 days before now
                "late.png,300,2024-05-02T01:00:00+02:00,\n"        // 2024-05-01T23:00Z: yesterday in UTC
                "src/,0,2024-05-02,directory\n"                    // today's midnight
                "plan.md,64,2024-04-27T12:00:00.5Z,\n");           // 5 days less half a second before now
  json scene = {{"application", "files"}, {"image", {400, 200}}, {"listing", "listing.csv"}, {"relevance", "today"}, {"now", "2024-05-02T12:00:00Z"}};
  const sdof::Frame today = build(scene, dir / "files.json");
  ASSERT_EQ(today.objects.size(), 6u);  // the page and 5 files
  auto r = relevance_by_name(today);
  EXPECT_EQ(r.at("notes.txt"), 1.0);
  EXPECT_EQ(r.at("src/"), 1.0);
  EXPECT_EQ(r.at("late.png"), 0.0);
  EXPECT_EQ(r.at("old.tar.gz"), 0.0);
  EXPECT_EQ(r.at("plan.md"), 0.0);
  // linear in age: ages 4 h, 240 h, 13 h, 12 h, 120 h - 0.5 s; r = 1 - (age - 4 h) / (236 h)
  scene["relevance"] = "age";
  r = relevance_by_name(build(scene, dir / "files.json"));
  const double h = 3600, span = 236 * h;
  EXPECT_NEAR(r.at("notes.txt"), 1.0, 1e-12);
  EXPECT_NEAR(r.at("old.tar.gz"), 0.0, 1e-12);
  EXPECT_NEAR(r.at("late.png"), 1 - 9 * h / span, 1e-12);
  EXPECT_NEAR(r.at("src/"), 1 - 8 * h / span, 1e-12);
  EXPECT_NEAR(r.at("plan.md"), 1 - (116 * h - 0.5) / span, 1e-12);
  // log age: the same order, a different spacing
  scene["age_scale"] = "log";
  r = relevance_by_name(build(scene, dir / "files.json"));
  const auto la = [](double age) { return std::log1p(age / 60); };
  EXPECT_NEAR(r.at("plan.md"), 1 - (la(120 * h - 0.5) - la(4 * h)) / (la(240 * h) - la(4 * h)), 1e-12);
}

TEST(SdofApplications, FilesBadListing) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  const json scene = {{"application", "files"}, {"image", {400, 200}}, {"listing", "listing.csv"}};
  write_listing(dir, "a.txt,1,2024-05-02T08:00:00Z,\nb.txt,2,,\n");
  std::string e = input_error([&] { build(scene, dir / "files.json"); });
  EXPECT_NE(e.find("listing.csv: line 3: column \"modified\": no date"), std::string::npos) << e;
  write_listing(dir, "a.txt,1,2024-05-02T08:00:00Z,\nb.txt,2,2024-02-30,\n");  // no 30 February
  e = input_error([&] { build(scene, dir / "files.json"); });
  EXPECT_NE(e.find("listing.csv: line 3: column \"modified\": expected ISO 8601"), std::string::npos) << e;
  write_listing(dir, "a.txt,1,yesterday,\n");
  e = input_error([&] { build(scene, dir / "files.json"); });
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  testing_files::write_file(dir / "listing.csv", "name,bytes,modified\na,1,2024-05-02\n");
  e = input_error([&] { build(scene, dir / "files.json"); });
  EXPECT_NE(e.find("listing.csv: line 1: expected a numeric column named 'size'"), std::string::npos) << e;
  json missing = scene;
  missing["listing"] = "nope.csv";
  e = input_error([&] { build(missing, dir / "files.json"); });
  EXPECT_NE(e.find("files.json: listing: file not found"), std::string::npos) << e;
  json bad_now = scene;
  write_listing(dir, "a.txt,1,2024-05-02T08:00:00Z,\n");
  bad_now["now"] = "2024-13-01";
  e = input_error([&] { build(bad_now, dir / "files.json"); });
  EXPECT_NE(e.find("files.json: now"), std::string::npos) << e;
}

// ---- scatterplot ------------------------------------------------------------------------
TEST(SdofApplications, ScatterplotRelevanceIsTheBrushDoi) {
  const json axes = {"Miles_per_Gallon", "Cylinders", "Displacement", "Horsepower", "Weight_in_lbs", "Acceleration", "Year"};
  const json scene = {{"application", "scatterplot"}, {"dataset", "cars"}, {"image", {320, 240}}, {"x", "Weight_in_lbs"},
                      {"y", "Miles_per_Gallon"}, {"axes", axes}, {"brushes", "../parcoords/cars_brushes.json"}};
  const sdof::Frame f = build(scene, kScenes / "inline.json");
  // the same brushes evaluated by core/brush on the same table and view
  const auto cars = load_dataset_cached(DatasetRef{"cars", {}});
  const Table& t = *cars->table();
  const AxisView view = parse_axis_view(JsonFields(scene, "inline.json"), t);
  const BrushSet brushes = load_brushes(fs::path(FCV_SOURCE_ROOT) / "scenes/parcoords/cars_brushes.json", t, view);
  const std::vector<double> doi = brush_doi(brushes, t, view, 1);
  const auto& x = t.find("Weight_in_lbs")->values;
  const auto& y = t.find("Miles_per_Gallon")->values;
  std::size_t finite = 0, selected = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) finite += std::isfinite(x[i]) && std::isfinite(y[i]);
  ASSERT_LT(finite, t.rows());  // cars has rows without MPG: they are left out
  ASSERT_EQ(f.objects.size(), finite + 2);  // the page, the axes, one dot per row with both values
  EXPECT_EQ(f.objects[1].name, "axes (" + std::to_string(t.rows() - finite) + " rows without x or y left out)");
  EXPECT_EQ(f.objects[1].relevance, 1.0);
  for (std::size_t k = 2; k < f.objects.size(); ++k) {
    const std::string& name = f.objects[k].name;
    ASSERT_EQ(name.rfind("row ", 0), 0u) << name;
    const std::size_t row = std::stoul(name.substr(4));
    EXPECT_EQ(f.objects[k].relevance, doi[row]) << name;
    EXPECT_NEAR(alpha_sum(f.objects[k].layer), 0.9 * std::numbers::pi * 9, 1e-3) << name;  // radius 3, alpha 0.9, inside the plot
    selected += doi[row] == 1.0;
  }
  EXPECT_GT(selected, 10u);             // the brush selects some cars
  EXPECT_LT(selected, finite - 10);     // and not all
}

TEST(SdofApplications, ScatterplotDoiRowsAndBadColumns) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  const auto cars = load_dataset_cached(DatasetRef{"cars", {}});
  const std::size_t rows = cars->table()->rows();
  std::string csv = "doi\n";
  for (std::size_t i = 0; i < rows; ++i) csv += std::to_string(double(i % 5) / 4) + "\n";
  testing_files::write_file(dir / "doi.csv", csv);
  json scene = {{"application", "scatterplot"}, {"dataset", "cars"}, {"image", {320, 240}}, {"x", "Horsepower"},
                {"y", "Acceleration"}, {"doi_rows", "doi.csv"}};
  const sdof::Frame f = build(scene, dir / "s.json");
  for (std::size_t k = 2; k < f.objects.size(); ++k) {
    const std::size_t row = std::stoul(f.objects[k].name.substr(4));
    EXPECT_EQ(f.objects[k].relevance, double(row % 5) / 4);
  }
  testing_files::write_file(dir / "doi.csv", "doi\n0.5\n");
  std::string e = input_error([&] { build(scene, dir / "s.json"); });
  EXPECT_NE(e.find("s.json: doi_rows"), std::string::npos) << e;
  scene.erase("doi_rows");
  scene["x"] = "Price";
  e = input_error([&] { build(scene, dir / "s.json"); });
  EXPECT_NE(e.find("s.json: x: no column \"Price\""), std::string::npos) << e;
  scene["x"] = "Name";
  e = input_error([&] { build(scene, dir / "s.json"); });
  EXPECT_NE(e.find("s.json: x: column \"Name\" is text"), std::string::npos) << e;
}

// ---- map --------------------------------------------------------------------------------
TEST(SdofApplications, MapLayersAndExactAreas) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  auto poly = [](std::initializer_list<std::array<double, 2>> ring) {
    json r = json::array();
    for (const auto& p : ring) r.push_back({p[0], p[1]});
    r.push_back(r.front());
    return r;
  };
  // the road's diagonal spans the extent (0,0)-(100,100): one data unit per pixel, y flipped
  const json doc = {
      {"type", "FeatureCollection"},
      {"features",
       {{{"type", "Feature"}, {"properties", {{"layer", "roads"}}}, {"geometry", {{"type", "LineString"}, {"coordinates", {{0, 0}, {100, 100}}}}}},
        {{"type", "Feature"}, {"properties", {{"layer", "buildings"}}},
         {"geometry", {{"type", "Polygon"}, {"coordinates", {poly({{20.5, 20.25}, {50.5, 20.25}, {50.5, 60.25}, {20.5, 60.25}})}}}}},
        {{"type", "Feature"}, {"properties", {{"layer", "parks"}}},
         {"geometry", {{"type", "Polygon"}, {"coordinates", {poly({{60, 60}, {90, 60}, {90, 90}, {60, 90}}), poly({{70, 70}, {80, 70}, {80, 80}, {70, 80}})}}}}},
        {{"type", "Feature"}, {"properties", {{"layer", "pois"}}}, {"geometry", {{"type", "Point"}, {"coordinates", {75.5, 30.5}}}}}}}};
  testing_files::write_file(dir / "town.geojson", doc.dump());
  json scene = {{"application", "map"}, {"image", {100, 100}}, {"geojson", "town.geojson"}, {"margin", 0},
                {"relevance", {{"roads", 1}, {"parks", 0.25}}},
                {"style", {{"buildings", {{"color", {1, 0, 0, 1}}}}, {"parks", {{"color", {0, 1, 0, 1}}}}, {"pois", {{"radius", 4}, {"color", {0, 0, 1, 1}}}}}}};
  const sdof::Frame f = build(scene, dir / "map.json");
  ASSERT_EQ(f.objects.size(), 5u);  // the land and 4 layers in file order
  EXPECT_EQ(f.objects[1].name, "roads");
  EXPECT_EQ(f.objects[2].name, "buildings");
  const auto r = relevance_by_name(f);
  EXPECT_EQ(r.at("roads"), 1.0);
  EXPECT_EQ(r.at("parks"), 0.25);
  EXPECT_EQ(r.at("buildings"), 0.0);  // default_relevance
  EXPECT_NEAR(alpha_sum(f.objects[2].layer), 30.0 * 40.0, 1e-6);
  EXPECT_NEAR(alpha_sum(f.objects[3].layer), 900.0 - 100.0, 1e-6);
  EXPECT_NEAR(alpha_sum(f.objects[4].layer), std::numbers::pi * 16, 1e-6);
  // the building's layer: frame x from 20.5, y from 100 - 60.25 = 39.75, grown by the layer's pad
  // max(width / 2, radius) + 1 = 4 (the default style's point radius 3): its box starts at (16, 35)
  EXPECT_EQ(f.objects[2].x0, 16);
  EXPECT_EQ(f.objects[2].y0, 35);
  // order puts parks first
  scene["order"] = {"parks"};
  const sdof::Frame g = build(scene, dir / "map.json");
  EXPECT_EQ(g.objects[1].name, "parks");
  EXPECT_EQ(g.objects[2].name, "roads");
}

TEST(SdofApplications, MapBadInput) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  const json scene = {{"application", "map"}, {"image", {100, 100}}, {"geojson", "town.geojson"}};
  testing_files::write_file(dir / "town.geojson", "{\"type\": \"FeatureCollection\", \"features\": [\n{\"type\": \"Feature\",, }]}");
  std::string e = input_error([&] { build(scene, dir / "map.json"); });
  EXPECT_NE(e.find("town.geojson:2:"), std::string::npos) << e;  // the parser's line and column
  const json road = {{"type", "Feature"}, {"properties", {{"layer", "roads"}}}, {"geometry", {{"type", "LineString"}, {"coordinates", {{0, 0}, {1, 1}}}}}};
  const json no_geometry = {{"type", "Feature"}, {"properties", {{"layer", "roads"}}}, {"geometry", nullptr}};
  testing_files::write_file(dir / "town.geojson", json({{"type", "FeatureCollection"}, {"features", {road, no_geometry}}}).dump());
  e = input_error([&] { build(scene, dir / "map.json"); });
  EXPECT_NE(e.find("town.geojson: features[1]: no geometry"), std::string::npos) << e;
  json bad_coords = road;
  bad_coords["geometry"]["coordinates"] = {{0, 0}, {"x", 1}};
  testing_files::write_file(dir / "town.geojson", json({{"type", "FeatureCollection"}, {"features", {road, road, bad_coords}}}).dump());
  e = input_error([&] { build(scene, dir / "map.json"); });
  EXPECT_NE(e.find("town.geojson: features[2]: expected a position"), std::string::npos) << e;
  testing_files::write_file(dir / "town.geojson", json({{"type", "FeatureCollection"}, {"features", {road}}}).dump());
  json unknown = scene;
  unknown["relevance"] = {{"motorways", 1}};
  e = input_error([&] { build(unknown, dir / "map.json"); });
  EXPECT_NE(e.find("map.json: relevance.motorways: no layer"), std::string::npos) << e;
  unknown["relevance"] = {{"roads", 1.5}};
  e = input_error([&] { build(unknown, dir / "map.json"); });
  EXPECT_NE(e.find("relevance.roads"), std::string::npos) << e;
}

// ---- volume -----------------------------------------------------------------------------
TEST(SdofApplications, VolumeObjectsWithDepths) {
  const fs::path dir = testing_files::fresh_test_dir("sdof");
  const json twolevel = {{"technique", "twolevel"}, {"dataset", "phantom-spheres:size=24"}, {"labels", "phantom-labels:size=24"},
                         {"camera", {{"azimuth", 30}, {"elevation", 20}, {"projection", "perspective"}}},
                         {"objects", {{{"label", 1}, {"name", "first"}, {"mode", "mip"}}, {{"label", 2}, {"mode", "mip"}}, {{"label", 3}, {"mode", "mip"}}}}};
  testing_files::write_file(dir / "tl.json", twolevel.dump());
  const json scene = {{"application", "volume"}, {"image", {48, 40}}, {"twolevel", "tl.json"}, {"relevance", {{"first", 1}, {"2", 0.5}}}};
  const sdof::Frame f = build(scene, dir / "v.json");
  ASSERT_EQ(f.objects.size(), 3u);
  EXPECT_EQ(f.width, 48);
  EXPECT_EQ(f.height, 40);
  const auto r = relevance_by_name(f);
  EXPECT_EQ(r.at("first"), 1.0);
  EXPECT_EQ(r.at("label 2"), 0.5);
  EXPECT_EQ(r.at("label 3"), 0.0);
  for (std::size_t i = 0; i < f.objects.size(); ++i) {
    EXPECT_GT(f.objects[i].depth, 0.0);
    EXPECT_GT(alpha_sum(f.objects[i].layer), 1.0) << f.objects[i].name;
    EXPECT_LE(f.objects[i].x0 + f.objects[i].layer.width, 48);
    if (i > 0) {
      EXPECT_GE(f.objects[i - 1].depth, f.objects[i].depth);  // far to near
    }
  }
  // the ray caster splits rows over threads: the layers are the same for 2 threads
  json two = scene;
  two["technique"] = "sdof";
  two["dataset"] = "none";
  const sdof::Frame g = sdof::build_application(Scene::parse(two, dir / "v.json"), 2);
  ASSERT_EQ(g.objects.size(), f.objects.size());
  for (std::size_t i = 0; i < f.objects.size(); ++i) {
    EXPECT_EQ(g.objects[i].layer.pixels, f.objects[i].layer.pixels) << f.objects[i].name;
    EXPECT_EQ(g.objects[i].x0, f.objects[i].x0);
  }
  json bad = scene;
  bad["relevance"] = {{"9", 1}};
  EXPECT_NE(input_error([&] { build(bad, dir / "v.json"); }).find("v.json: relevance.9"), std::string::npos);
}

}  // namespace fcv::test::sdof_apps
