// The procedural process with scripted events (procedural_process.h).
#include "reference/processvis/procedural_process.h"

#include "core/error.h"

#include <cmath>
#include <numbers>

namespace fcv::processvis {

namespace {

// splitmix64 (Steele, Lea, Flood 2014) of the seed and two indices, as a uniform double in [0, 1).
double procedural_process_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + a * 0xBF58476D1CE4E5B9ull + b * 0x94D049BB133111EBull + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53;
}

// The uniform streams: per sensor its period and phase, per group its anchor's three coordinates.
enum ProceduralStream : std::uint64_t { kPeriodStream = 1, kPhaseStream = 2, kAnchorStream = 3 };

int procedural_event_sensor(const JsonFields& e, int sensors) {
  if (!e.has("sensor")) e.fail("sensor", "missing required field (a sensor index or id s<k>)");
  const auto& v = e.json().at("sensor");
  int s = -1;
  if (v.is_string()) {
    const std::string id = v.get<std::string>();
    // at most 9 digits: std::stoi cannot overflow (and every index above 10^5 is out of range anyway)
    if (id.size() > 1 && id.size() <= 10 && id[0] == 's' && id.find_first_not_of("0123456789", 1) == std::string::npos)
      s = std::stoi(id.substr(1));
  } else {
    s = int(e.integer("sensor", std::nullopt, 0));
  }
  if (s < 0 || s >= sensors) e.fail("sensor", "expected a sensor index 0.." + std::to_string(sensors - 1) + " or id s<k>");
  return s;
}

}  // namespace

ProceduralProcess parse_procedural_process(const JsonFields& f) {
  f.warn_unknown({"sensors", "group_size", "seed", "duration", "sample_interval", "events"});
  ProceduralProcess p;
  constexpr long kMaxSensors = 100000;
  p.sensors = int(f.integer("sensors", p.sensors, 1, kMaxSensors));
  p.group_size = int(f.integer("group_size", p.group_size, 1, p.sensors));
  p.seed = std::uint64_t(f.integer("seed", 1, 0));
  p.duration = f.number("duration", p.duration, 0);
  p.sample_interval = f.number("sample_interval", p.sample_interval, 1e-6);
  constexpr double kMaxSamples = 1e7;
  if (p.duration / p.sample_interval > kMaxSamples) f.fail("duration", "more than 1e7 samples");
  if (f.has("events"))
    for (const auto& e : f.array("events")) {
      e.warn_unknown({"type", "sensor", "start", "end", "rate", "excess", "amplitude", "period"});
      ProcessEvent ev;
      const std::string type = e.choice("type", {"drift", "alarm", "oscillation"});
      ev.kind = type == "drift" ? EventKind::Drift : type == "alarm" ? EventKind::Alarm : EventKind::Oscillation;
      ev.sensor = procedural_event_sensor(e, p.sensors);
      ev.start = e.number("start", 0, 0);
      ev.end = e.number("end", 1e300);
      if (!(ev.end > ev.start)) e.fail("end", "expected end > start");
      ev.rate = e.number("rate", 0.1);
      ev.excess = e.number("excess", ev.excess, 1e-6);
      ev.amplitude = e.number("amplitude", ev.amplitude);
      ev.period = e.number("period", ev.period, 1e-6);
      p.events.push_back(ev);
    }
  return p;
}

double procedural_value(const ProceduralProcess& p, int sensor, double t) {
  const auto s = std::uint64_t(sensor);
  const double period = kProceduralPeriodMin + (kProceduralPeriodMax - kProceduralPeriodMin) * procedural_process_uniform(p.seed, kPeriodStream, s);
  const double phase = 2 * std::numbers::pi * procedural_process_uniform(p.seed, kPhaseStream, s);
  double v = kProceduralMean + kProceduralAmplitude * std::sin(2 * std::numbers::pi * t / period + phase);
  bool alarm = false;
  double alarm_value = 0;
  for (const auto& e : p.events) {
    if (e.sensor != sensor || t < e.start) continue;
    switch (e.kind) {
      case EventKind::Drift: v += e.rate * (std::min(t, e.end) - e.start); break;
      case EventKind::Oscillation:
        if (t < e.end) v += e.amplitude * std::sin(2 * std::numbers::pi * (t - e.start) / e.period);
        break;
      case EventKind::Alarm:
        if (t < e.end) {
          alarm = true;
          alarm_value = kProceduralRangeMax + e.excess * (kProceduralRangeMax - kProceduralRangeMin);
        }
        break;
    }
  }
  return alarm ? alarm_value : v;
}

void make_procedural_process(const ProceduralProcess& p, const WireFrame& wire, ProcessDescription& d, ProcessStream& stream) {
  d = ProcessDescription{};
  d.file = "procedural process";
  for (int s = 0; s < p.sensors; ++s) {
    SensorSpec sp;
    sp.id = sp.column = sp.caption = "s" + std::to_string(s);
    sp.unit = "%";
    sp.range_min = kProceduralRangeMin;
    sp.range_max = kProceduralRangeMax;
    sp.scale_min = kProceduralScaleMin;
    sp.scale_max = kProceduralScaleMax;
    d.sensors.push_back(sp);
  }
  const int groups = (p.sensors + p.group_size - 1) / p.group_size;
  for (int g = 0; g < groups; ++g) {
    SensorGroup grp;
    grp.id = grp.caption = "g" + std::to_string(g);
    for (int s = g * p.group_size; s < std::min(p.sensors, (g + 1) * p.group_size); ++s) grp.sensors.push_back(s);
    const bool gauges = g % 2 == 0;
    grp.levels = standard_lod_tree(grp.sensors, grp.sensors.size() == 1 ? (gauges ? InstrumentType::Gauge : InstrumentType::Bar)
                                                                         : (gauges ? InstrumentType::MultiGauge : InstrumentType::Bars));
    Eigen::Vector3d lo = wire.bounds[0], hi = wire.bounds[1];
    if (!wire.part_centres.empty()) {
      // the part's own extent is not kept; its centre, spread by a fraction of the model's size
      constexpr double kPartSpread = 0.08;
      const Eigen::Vector3d c = wire.part_centres[std::size_t(g) % wire.part_centres.size()];
      const Eigen::Vector3d half = kPartSpread * (wire.bounds[1] - wire.bounds[0]);
      lo = (c - half).cwiseMax(wire.bounds[0]);
      hi = (c + half).cwiseMin(wire.bounds[1]);
    }
    Eigen::Vector3d a;
    for (int k = 0; k < 3; ++k)
      a[k] = lo[k] + (hi[k] - lo[k]) * procedural_process_uniform(p.seed, kAnchorStream, std::uint64_t(g) * 3 + std::uint64_t(k));
    for (int s : grp.sensors) d.sensors[std::size_t(s)].anchor = a;
    d.groups.push_back(std::move(grp));
  }
  stream = ProcessStream{};
  stream.file = "procedural process";
  const auto samples = std::size_t(std::floor(p.duration / p.sample_interval)) + 1;
  for (std::size_t i = 0; i < samples; ++i) stream.times.push_back(double(i) * p.sample_interval);
  stream.values.assign(std::size_t(p.sensors), std::vector<double>(samples));
  for (int s = 0; s < p.sensors; ++s)
    for (std::size_t i = 0; i < samples; ++i) stream.values[std::size_t(s)][i] = procedural_value(p, s, stream.times[i]);
}

}  // namespace fcv::processvis
