// The procedural process (scene field "process": {"procedural": {...}}; scenes/processvis/README.md):
// `sensors` sensors in groups of `group_size`, each a smooth signal
//     v_s(t) = m + a sin(2 pi t / P_s + phi_s),   m = 50, a = 15, P_s in [60, 240) s, phi_s in [0, 2 pi)
// (P_s, phi_s from splitmix64 of the seed and the sensor), inside the admissible range [20, 80] of
// the display scale [0, 100], plus scripted events on one sensor each, so that alarm times are
// known (thesis ch. 7, TECHNIQUES.md §6):
//   drift        from `start`: + rate (t - start), until `end`, then held;
//   alarm        on [start, end): the value is range_max + excess (range_max - range_min), outside the range;
//   oscillation  on [start, end): + amplitude sin(2 pi (t - start) / period).
// The stream samples v at t = 0, dt, 2 dt, ... up to `duration`; with sample and hold
// (ProcessStream::sample_at) an event starting at a multiple of dt shows exactly then. Anchors: group
// g sits on the model's part g mod parts, at a point inside the part's bounds (or the model's when
// it has no named parts) given by the seed.
#pragma once
#include "core/json_fields.h"
#include "reference/processvis/process_model.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fcv::processvis {

enum class EventKind { Drift, Alarm, Oscillation };

struct ProcessEvent {
  EventKind kind = EventKind::Alarm;
  int sensor = 0;
  double start = 0, end = 1e300;
  double rate = 0;         // drift, units per second
  double excess = 0.1;     // alarm, fraction of the admissible range beyond its max
  double amplitude = 10;   // oscillation, units
  double period = 10;      // oscillation, seconds
};

struct ProceduralProcess {
  int sensors = 16;
  int group_size = 4;
  std::uint64_t seed = 1;
  double duration = 600;        // seconds
  double sample_interval = 1;   // seconds
  std::vector<ProcessEvent> events;
};

// The signal's constants (see the file comment).
inline constexpr double kProceduralMean = 50, kProceduralAmplitude = 15;
inline constexpr double kProceduralRangeMin = 20, kProceduralRangeMax = 80;
inline constexpr double kProceduralScaleMin = 0, kProceduralScaleMax = 100;
inline constexpr double kProceduralPeriodMin = 60, kProceduralPeriodMax = 240;

// Parses {"sensors", "group_size", "seed", "duration", "sample_interval", "events": [{"type",
// "sensor" (index or id "s<k>"), "start", "end", "rate" | "excess" | "amplitude", "period"}]}.
ProceduralProcess parse_procedural_process(const JsonFields& f);

// v_s(t) with every event applied (exact, not sampled).
double procedural_value(const ProceduralProcess& p, int sensor, double t);
// Sensors "s<k>" (range and scale above), groups "g<k>" with the standard LOD tree (multi-gauge
// for even groups, single bars for odd ones), anchors on the wire frame's parts; the sampled stream.
void make_procedural_process(const ProceduralProcess& p, const WireFrame& wire, ProcessDescription& d, ProcessStream& stream);

}  // namespace fcv::processvis
