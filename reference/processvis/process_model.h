// The process model of a processvis scene (thesis ch. 7, TECHNIQUES.md §6): the process
// description (sensors with units, admissible ranges, display scales and 3D anchors; sensor
// groups, each with its LOD tree of instruments), the stream of values (a CSV time series or
// the procedural process), the wire-frame model the anchors sit on, and the per-scene settings
// (camera, time or rotating frames, DOI policy, layout parameters). Parsed by process.cpp
// (description, stream) and processvis_scene.cpp (the scene); scenes/processvis/README.md
// documents every field.
#pragma once
#include "core/camera.h"
#include "core/mesh.h"
#include "reference/processvis/layout.h"

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fcv::processvis {

// The instrument kinds of thesis §7 (TECHNIQUES.md §6). `Bars` is one single bar per sensor side
// by side in one box (the most detailed level of the thesis' example LOD tree).
enum class InstrumentType { Bar, Bars, Gauge, Led, Numeric, Trace, Icon, Text, MultiBar, MultiGauge };
enum class NumericBase { Decimal, Hex, Binary };

const char* to_string(InstrumentType type);
// "bar", "bars", "gauge", "led", "numeric", "trace", "icon", "text", "multibar", "multigauge".
const std::vector<std::string>& instrument_type_names();
InstrumentType instrument_type_from_name(const std::string& name);  // one of instrument_type_names()

// A discrete interval of values shown by an icon or text instrument: value in [from, to).
struct ValueInterval {
  double from = 0, to = 0;
  std::string label;  // text instrument: the word; icon: "ok", "warning", "off" (the glyph shown)
};

struct SensorSpec {
  std::string id;
  std::string column;   // the stream's CSV column (default: the id)
  std::string caption;  // default: the id
  std::string unit;
  double range_min = 0, range_max = 1;  // admissible range: a value outside it is an alarm
  double scale_min = 0, scale_max = 1;  // the instrument's display scale (default: the admissible range widened by 25%)
  // The 3D anchor: a named part of the model (its centre) or a point.
  std::string anchor_part;  // empty: `anchor` is the point
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  bool in_range(double v) const { return v >= range_min && v <= range_max; }
};

// One level of a group's LOD tree: one instrument (over some of the group's sensors) in a box.
struct LodLevel {
  std::string id;
  InstrumentType type = InstrumentType::Bar;
  std::vector<int> sensors;  // indices into ProcessDescription::sensors
  double width = 0, height = 0;  // the box at this level, px
  double min_doi = 0;            // chosen when the group's DOI >= min_doi (the most detailed such level)
  NumericBase base = NumericBase::Decimal;  // numeric
  int digits = 1;                           // numeric: decimals shown
  int history = 0;                          // bar / gauge / multi-*: past values drawn (history encoding)
  double trace_seconds = 60;                // trace: the time window
  std::vector<ValueInterval> intervals;     // icon / text
  std::string caption;                      // default: the group's caption
};

struct SensorGroup {
  std::string id;
  std::string caption;
  std::vector<int> sensors;
  std::vector<LodLevel> levels;  // most detailed first, most compact last (the LOD tree's path)
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // resolved: the mean of its sensors' anchors
};

struct ProcessDescription {
  std::string file;  // for errors
  std::string time_column = "time";  // the stream's timestamp column, seconds
  std::vector<SensorSpec> sensors;
  std::vector<SensorGroup> groups;  // every sensor is in at least one group (implicit single-sensor groups)
  int sensor_index(const std::string& id) const;  // -1 when unknown
};

// The stream: sample times (non-decreasing) and one value per sensor per sample. A value at time t
// is the last sample at or before t (sample and hold; the first sample before the stream starts),
// so an event scripted at a sample time takes effect exactly then.
struct ProcessStream {
  std::string file;
  std::vector<double> times;
  std::vector<std::vector<double>> values;  // [sensor][sample]
  std::size_t sample_at(double t) const;    // index of the value shown at time t
  double value(int sensor, double t) const { return values[std::size_t(sensor)][sample_at(t)]; }
};

// The wire frame of the model: segments in world space and the named parts (anchoring.h).
struct WireFrame {
  std::vector<std::array<Eigen::Vector3d, 2>> segments;
  std::vector<std::string> part_names;
  std::vector<Eigen::Vector3d> part_centres;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the bounds' centre (the camera's origin)
  double radius = 1;                                 // the bounding sphere's radius
  std::array<Eigen::Vector3d, 2> bounds{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

// DOI sources (lod.h): a lens around a cursor, a fixed focus region, alarms.
struct LodPolicy {
  bool lens = false;
  double lens_x = 0, lens_y = 0, lens_radius = 0;  // px; DOI falls linearly from 1 at the cursor to 0 at the radius
  bool focus = false;
  std::array<double, 4> focus_rect{0, 0, 0, 0};    // x0, y0, x1, y1 px: DOI 1 for anchors inside
  bool alarms = true;                              // DOI 1 while any of a group's sensors is outside its range
  double base_doi = 0;                             // DOI of every group otherwise
};

struct ProcessScene {
  std::string file;  // the scene file
  ProcessDescription description;
  ProcessStream stream;
  std::shared_ptr<const Mesh> model;
  WireFrame wire;
  CameraSpec camera;
  int width = 1920, height = 1080;
  double time = 0;                  // seconds into the stream at frame 0
  int frames = 1;
  double rotate_deg_per_frame = 0;  // azimuth step per frame
  double seconds_per_frame = 0;     // stream time step per frame
  LodPolicy lod;
  LayoutParams layout;
  int font_size = 11;               // instrument captions and labels, px

  double frame_time(int frame) const { return time + seconds_per_frame * frame; }
  CameraSpec frame_camera(int frame) const {
    CameraSpec c = camera;
    c.azimuth_deg += rotate_deg_per_frame * frame;
    return c;
  }
};

// ---- process.cpp: the description (JSON) and the stream (CSV) ----------------------------------
// The box of an instrument of `type` over `sensors` sensors when a level gives no "size", px.
std::array<double, 2> default_instrument_size(InstrumentType type, int sensors);
// The standard LOD tree over `sensors` (thesis §7's example): the detailed instrument (with a
// history of kDefaultHistory values), a multi-bar when there are several sensors, a numeric
// average, an LED; thresholds default_min_doi (lod.h).
inline constexpr int kDefaultHistory = 6;
std::vector<LodLevel> standard_lod_tree(const std::vector<int>& sensors, InstrumentType detailed);
// The description document (scenes/processvis/README.md "Process description"); `file` names it
// in errors. Sensors in no group get a group of their own with standard_lod_tree.
ProcessDescription parse_process_description(const nlohmann::json& doc, const std::string& file);
ProcessDescription read_process_description(const std::filesystem::path& path);
// The CSV stream: a time column and a column per sensor (SensorSpec::column). InputError naming
// the file, line and field for a sensor without a column, a non-numeric value, a timestamp going
// backwards, an empty stream.
ProcessStream read_process_stream(const std::filesystem::path& path, const ProcessDescription& d);

}  // namespace fcv::processvis
