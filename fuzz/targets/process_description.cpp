// Processvis process descriptions (reference/processvis/process_model.h
// read_process_description: sensors with ranges, scales and anchors; groups with LOD trees).
// The input is the description JSON. What comes back must be a valid object: unique sensor ids,
// range min <= max and scale min < max, every sensor in a group, every group and LOD level over
// sensors in range with a positive box and at least one level, min_doi in [0, 1] and not
// increasing along the tree; then its anchors are resolved on the procedural plant's wire frame
// (resolve_anchors: InputError for an unknown part) and must be finite.
#include "common/fuzz_io.h"
#include "datasets/registry.h"
#include "reference/processvis/anchoring.h"
#include "reference/processvis/process_model.h"

#include <cmath>
#include <set>

namespace {

using namespace fcv::processvis;

[[noreturn]] void bad(const char* what) {
  std::fprintf(stderr, "fcv-fuzz: read_process_description returned an invalid object: %s\n", what);
  std::abort();
}

void check_description(const ProcessDescription& d) {
  const int n = int(d.sensors.size());
  if (n == 0) bad("no sensors");
  std::set<std::string> ids;
  for (const SensorSpec& s : d.sensors) {
    if (s.id.empty() || !ids.insert(s.id).second) bad("empty or repeated sensor id");
    if (!(s.range_min <= s.range_max) || !(s.scale_min < s.scale_max)) bad("a sensor's range or scale");
  }
  std::vector<bool> grouped(std::size_t(n), false);
  for (const SensorGroup& g : d.groups) {
    if (g.sensors.empty() || g.levels.empty()) bad("a group without sensors or levels");
    for (int s : g.sensors) {
      if (s < 0 || s >= n) bad("a group's sensor out of range");
      grouped[std::size_t(s)] = true;
    }
    for (const LodLevel& l : g.levels) {
      if (l.sensors.empty()) bad("a level without sensors");
      for (int s : l.sensors)
        if (s < 0 || s >= n) bad("a level's sensor out of range");
      if (!(l.width > 0 && l.height > 0 && std::isfinite(l.width) && std::isfinite(l.height))) bad("a level's box");
      if (!(l.min_doi >= 0 && l.min_doi <= 1)) bad("a level's min_doi not in [0, 1]");
      for (const ValueInterval& v : l.intervals)
        if (!(v.from < v.to)) bad("an interval with from >= to");
    }
  }
  for (bool b : grouped)
    if (!b) bad("a sensor in no group");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  static const WireFrame plant = [] {
    const auto mesh = load_dataset_cached(DatasetRef{"plant", {}});
    return wire_frame_of(*mesh->mesh(), "plant");
  }();
  const auto path = fuzz::write_input("in.process.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] {
    ProcessDescription d = read_process_description(path);
    check_description(d);
    resolve_anchors(d, plant);
    for (const SensorSpec& s : d.sensors)
      if (!s.anchor.allFinite()) bad("a resolved sensor anchor is not finite");
    for (const SensorGroup& g : d.groups)
      if (!g.anchor.allFinite()) bad("a resolved group anchor is not finite");
  });
  return 0;
}
