// Loading an sdof scene (sdof_scene.h; TECHNIQUES.md §5, thesis §6.3-6.5): the application's
// frame, each object's blur from its relevance, the cameras' depths, and the time fields.
//
// The technique fields (beside "application" and that application's own fields):
//   "blur": {"threshold": t, "step": s, "max": b_max, "min_difference": d, "max_limit": L}
//       the blur function of Fig. 6.3: b = 0 for r >= t, else s + (t - r) / t (b_max - s);
//       t in (0, 1] (default 0.5), s > 0 (2), b_max >= s (16). Calibration (§6.5.1 b): with
//       d > 0 (default 0: off) b_max grows, at most to L (>= b_max, default 64), until every two
//       distinct relevances below t present in the frame get blurs at least d apart.
//   "blur": b      (a number >= 0) every object's blur is b, whatever its relevance (the single
//                  full-image blur of the suite); an application's own per-object "blur" wins.
//   "lens": {"model": "2d" | "3d", "diameter": D, "focal_length": f, "pixels_per_unit": p,
//            "focus": z_focus (2d), "side": "behind" | "front"}   (cameras.h)
//       2d: the photo-realistic camera places each object at the depth z of eq. 6.2 for its
//           blur before any animation (recorded as the object's depth, with the perspective
//           rescale z / z_focus);
//       3d: the adaptive camera computes each object's focus distance (eq. 6.4) from the depth
//           the application gave it (an object without a depth is an error). The blur itself
//           stays b = blur(r): the cameras say where the lens would put it.
//   "time_s": t    the frame's time (default 0), for the two animations (transitions.h):
//   "transition": {"from": [r_0, r_1, ...] | {<fields>}, "duration_s": T, "easing": "linear" | "smoothstep"}
//       the display changed at t = 0 from the relevances `from` (one per object, in the
//       application's order) or from the scene with the fields `from` merged over it (e.g.
//       {"square": "d4"} for another chess question; it must give as many objects); each b
//       moves from its old to its new value over T seconds (default 1, smoothstep).
//   "autofocus": {"timeout_s": T0, "duration_s": T1, "easing": ...}
//       after T0 seconds (default 3) every blur goes to 0 over T1 seconds (default 0.5).
// Errors name the file and the field: objects[i].relevance outside [0, 1], blur.threshold
// outside (0, 1], blur.step <= 0, blur.max < blur.step, an impossible lens, a transition whose
// source gives another number of objects.
#include "reference/sdof/sdof_scene.h"

#include "core/error.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/cameras.h"
#include "reference/sdof/transitions.h"

#include <cmath>
#include <optional>
#include <set>

namespace fcv::sdof {

namespace scene_detail {

constexpr double kDefaultMaxBlurLimit = 64.0;
constexpr std::size_t kMaxDetailedObjects = 256;  // the record lists at most this many objects

std::string shown(double v) { return nlohmann::json(v).dump(); }  // shortest round-trip text

struct BlurSpec {
  std::optional<double> every;  // "blur": number
  BlurFunction function;
  double min_difference = 0.0;
  double max_limit = kDefaultMaxBlurLimit;
};

BlurSpec parse_blur(const JsonFields& f) {
  BlurSpec spec;
  if (!f.has("blur")) return spec;
  if (f.json().at("blur").is_number()) {
    spec.every = f.number("blur", std::nullopt, 0.0);
    return spec;
  }
  const JsonFields b = f.child("blur");
  b.warn_unknown({"threshold", "step", "max", "min_difference", "max_limit"});
  BlurFunction& fn = spec.function;
  fn.threshold = b.number("threshold", fn.threshold, std::nullopt, 1.0);
  if (!(fn.threshold > 0)) b.fail("threshold", "expected a threshold t in (0, 1]");
  fn.step = b.number("step", fn.step);
  if (!(fn.step > 0)) b.fail("step", "expected a step height s > 0");
  fn.max_blur = b.number("max", fn.max_blur);
  if (!(fn.max_blur >= fn.step)) b.fail("max", "expected b_max >= step (" + shown(fn.step) + ")");
  spec.min_difference = b.number("min_difference", 0.0, 0.0);
  spec.max_limit = b.number("max_limit", std::max(kDefaultMaxBlurLimit, fn.max_blur));
  if (!(spec.max_limit >= fn.max_blur)) b.fail("max_limit", "expected max_limit >= max (" + shown(fn.max_blur) + ")");
  return spec;
}

void check_relevances(const Frame& frame, const JsonFields& f) {
  for (std::size_t i = 0; i < frame.objects.size(); ++i) {
    const double r = frame.objects[i].relevance;
    if (!(r >= 0 && r <= 1))
      f.fail("objects[" + std::to_string(i) + "].relevance",
             "expected a relevance in [0, 1], got " + shown(r) + " (object \"" + frame.objects[i].name + "\")");
  }
}

// Every object's blur from `relevances` (one per object); objects whose blur the application
// gave keep it. Returns the blur function after calibration on the relevances present.
BlurFunction assign_blurs(Frame& frame, const std::vector<double>& relevances, const BlurSpec& spec) {
  std::vector<double> present;
  for (std::size_t i = 0; i < frame.objects.size(); ++i)
    if (!frame.objects[i].blur_given) present.push_back(relevances[i]);
  const BlurFunction fn = spec.min_difference > 0 ? calibrate(spec.function, spec.min_difference, spec.max_limit, present) : spec.function;
  for (std::size_t i = 0; i < frame.objects.size(); ++i) {
    Object& o = frame.objects[i];
    if (!o.blur_given) o.blur = spec.every ? *spec.every : fn.blur(relevances[i]);
  }
  return fn;
}

std::vector<double> relevances_of(const Frame& frame) {
  std::vector<double> r;
  for (const Object& o : frame.objects) r.push_back(o.relevance);
  return r;
}

std::string object_where(const Scene& scene, const Frame& frame, std::size_t i) {
  return scene.file.string() + ": objects[" + std::to_string(i) + "] (\"" + frame.objects[i].name + "\")";
}

// The blurs of the display before the transition, one per object.
std::vector<double> blurs_before(const Scene& scene, const JsonFields& t, const Frame& frame, const BlurSpec& spec, int threads) {
  const nlohmann::json& from = t.json().at("from");
  if (from.is_array()) {
    const std::vector<double> old_r = t.numbers("from", frame.objects.size());
    for (std::size_t i = 0; i < old_r.size(); ++i)
      if (!(old_r[i] >= 0 && old_r[i] <= 1)) t.fail("from[" + std::to_string(i) + "]", "expected a relevance in [0, 1]");
    Frame old = frame;
    assign_blurs(old, old_r, spec);
    std::vector<double> b;
    for (const Object& o : old.objects) b.push_back(o.blur);
    return b;
  }
  if (!from.is_object()) t.fail("from", "expected a list of relevances (one per object) or an object of scene fields");
  nlohmann::json before = scene.json;
  before.erase("transition");
  before.erase("time_s");
  before.erase("autofocus");
  before.merge_patch(from);
  const SdofScene old = load_sdof_scene(Scene::parse(before, scene.file), threads);
  if (old.frame.objects.size() != frame.objects.size())
    t.fail("from", "the display before gives " + std::to_string(old.frame.objects.size()) + " objects, this one " +
                       std::to_string(frame.objects.size()) + " (a transition pairs objects by their order)");
  std::vector<double> b;
  for (const Object& o : old.frame.objects) b.push_back(o.blur);
  return b;
}

Easing parse_easing(const JsonFields& f) {
  return f.choice("easing", {"linear", "smoothstep"}, "smoothstep") == "linear" ? Easing::Linear : Easing::Smoothstep;
}

}  // namespace scene_detail

SdofScene load_sdof_scene(const Scene& scene, int threads) {
  using namespace scene_detail;
  const JsonFields f = scene.fields();
  SdofScene s;
  s.frame = build_application(scene, threads);
  Frame& frame = s.frame;
  check_relevances(frame, f);
  const BlurSpec spec = parse_blur(f);
  s.blur_function = assign_blurs(frame, relevances_of(frame), spec);
  const std::size_t n = frame.objects.size();
  nlohmann::json objects = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(n, kMaxDetailedObjects); ++i)
    objects.push_back({{"name", frame.objects[i].name}, {"relevance", frame.objects[i].relevance}, {"blur", frame.objects[i].blur}});

  if (f.has("lens")) {
    const LensCamera camera = parse_lens(f.child("lens"));
    for (std::size_t i = 0; i < n; ++i) {
      Object& o = frame.objects[i];
      const std::string where = object_where(scene, frame, i);
      nlohmann::json d;
      if (camera.model == LensCamera::Model::Photo2D) {
        o.depth = depth_for_blur(camera.lens, o.blur, camera.focus, camera.side, where);
        d = {{"depth", o.depth}, {"rescale", perspective_rescale(o.depth, camera.focus)}, {"focus", camera.focus}};
      } else {
        if (!(o.depth > 0)) fail_input(where, "lens.model \"3d\" needs each object's depth, and the application gave none");
        d = {{"depth", o.depth}, {"focus", focus_for_blur(camera.lens, o.blur, o.depth, camera.side, where)}};
      }
      if (i < kMaxDetailedObjects) objects[i].update(d);
    }
  } else {
    for (std::size_t i = 0; i < std::min(n, kMaxDetailedObjects); ++i)
      if (frame.objects[i].depth > 0) objects[i]["depth"] = frame.objects[i].depth;
  }

  const double time_s = f.number("time_s", 0.0, 0.0);
  if (f.has("transition")) {
    const JsonFields t = f.child("transition");
    t.warn_unknown({"from", "duration_s", "easing"});
    Transition transition;
    transition.duration_s = t.number("duration_s", transition.duration_s);
    if (!(transition.duration_s > 0)) t.fail("duration_s", "expected a duration > 0 seconds");
    transition.easing = parse_easing(t);
    if (!t.has("from")) t.fail("from", "missing required field");
    const std::vector<double> before = blurs_before(scene, t, frame, spec, threads);
    for (std::size_t i = 0; i < n; ++i) {
      Object& o = frame.objects[i];
      if (i < kMaxDetailedObjects) objects[i]["blur_from"] = before[i];
      o.blur = transition_blur(before[i], o.blur, time_s, transition);
    }
  }
  if (f.has("autofocus")) {
    const JsonFields a = f.child("autofocus");
    a.warn_unknown({"timeout_s", "duration_s", "easing"});
    Autofocus autofocus;
    autofocus.timeout_s = a.number("timeout_s", autofocus.timeout_s, 0.0);
    autofocus.duration_s = a.number("duration_s", autofocus.duration_s, 0.0);
    autofocus.easing = parse_easing(a);
    const double keep = autofocus_factor(time_s, autofocus);
    for (Object& o : frame.objects) o.blur *= keep;
  }
  if (f.has("transition") || f.has("autofocus"))
    for (std::size_t i = 0; i < std::min(n, kMaxDetailedObjects); ++i) objects[i]["blur_now"] = frame.objects[i].blur;

  std::set<double> distinct;
  for (const Object& o : frame.objects) distinct.insert(o.blur);
  const BlurFunction& fn = s.blur_function;
  s.details = {{"application", f.string("application")},
               {"objects_total", n},
               {"distinct_blurs", distinct.size()},
               {"time_s", time_s},
               {"objects", objects}};
  if (!spec.every)
    s.details["blur_function"] = {{"threshold", fn.threshold}, {"step", fn.step}, {"max", fn.max_blur},
                                  {"calibrated", fn.max_blur != spec.function.max_blur}};
  if (n > kMaxDetailedObjects) s.details["objects_omitted"] = n - kMaxDetailedObjects;
  return s;
}

}  // namespace fcv::sdof
