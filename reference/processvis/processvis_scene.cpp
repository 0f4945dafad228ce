// Loading a processvis scene (processvis_scene.h; scenes/processvis/README.md): the wire-frame
// model ("dataset"), the process (a description and a CSV stream, or the procedural process),
// the camera, the time or the rotating frames, the DOI policy ("lod") and the layout parameters
// ("layout", layout.h). The per-frame work (LOD, layout problem, drawing) is in frame.cpp.
#include "core/error.h"
#include "datasets/registry.h"
#include "reference/processvis/anchoring.h"
#include "reference/processvis/procedural_process.h"
#include "reference/processvis/process_model.h"
#include "reference/processvis/processvis_scene.h"

namespace fcv::processvis {

namespace {

constexpr long kMaxFrames = 100000;
constexpr long kMaxFontSize = 64, kMinFontSize = 6;

LodPolicy parse_lod_policy(const JsonFields& f) {
  f.warn_unknown({"lens", "focus", "alarms", "base_doi"});
  LodPolicy p;
  if (f.has("lens")) {
    const JsonFields lens = f.child("lens");
    lens.warn_unknown({"x", "y", "radius"});
    p.lens = true;
    p.lens_x = lens.number("x");
    p.lens_y = lens.number("y");
    p.lens_radius = lens.number("radius", std::nullopt, 1e-9);
  }
  if (f.has("focus")) {
    const auto r = f.numbers("focus", 4);
    if (!(r[0] <= r[2] && r[1] <= r[3])) f.fail("focus", "expected [x0, y0, x1, y1] with x0 <= x1, y0 <= y1");
    p.focus = true;
    p.focus_rect = {r[0], r[1], r[2], r[3]};
  }
  p.alarms = f.boolean("alarms", true);
  p.base_doi = f.number("base_doi", 0, 0, 1);
  return p;
}

// The process: {"description": FILE, "stream": FILE} (relative to the scene) or {"procedural": {...}}.
void load_process(const JsonFields& f, const std::filesystem::path& base, ProcessScene& s) {
  f.warn_unknown({"description", "stream", "procedural"});
  if (f.has("procedural")) {
    if (f.has("description") || f.has("stream")) f.fail("procedural", "expected either \"procedural\" or \"description\" + \"stream\"");
    make_procedural_process(parse_procedural_process(f.child("procedural")), s.wire, s.description, s.stream);
  } else {
    auto resolve = [&](const std::string& key) {
      std::filesystem::path p = f.string(key);
      return p.is_absolute() ? p : base / p;
    };
    s.description = read_process_description(resolve("description"));
    s.stream = read_process_stream(resolve("stream"), s.description);
  }
  resolve_anchors(s.description, s.wire);
}

}  // namespace

std::shared_ptr<const ProcessScene> load_process_scene(const Scene& scene) {
  const JsonFields f = scene.fields();
  auto s = std::make_shared<ProcessScene>();
  s->file = scene.file.string();
  const auto data = load_dataset_cached(scene.dataset);
  if (!data->mesh()) f.fail("dataset", "expected a wire-frame model (a mesh: \"plant\", .vtp or .vtk), got a " + std::string(data->kind()));
  s->model = std::shared_ptr<const Mesh>(data, data->mesh());
  s->wire = wire_frame_of(*s->model, scene.dataset.display());
  s->camera = scene.camera;
  s->width = scene.width;
  s->height = scene.height;
  if (!f.has("process")) f.fail("process", "expected {\"description\": ..., \"stream\": ...} or {\"procedural\": {...}}");
  load_process(f.child("process"), scene.base_dir(), *s);
  s->time = f.number("time", s->stream.times.front());
  s->frames = int(f.integer("frames", 1, 1, kMaxFrames));
  s->rotate_deg_per_frame = f.number("rotate_deg_per_frame", 0);
  s->seconds_per_frame = f.number("seconds_per_frame", 0, 0);
  if (f.has("lod")) s->lod = parse_lod_policy(f.child("lod"));
  const nlohmann::json no_layout = nlohmann::json::object();
  s->layout = f.has("layout") ? parse_layout_params(f.child("layout")) : parse_layout_params(JsonFields(no_layout, s->file, "layout"));
  s->font_size = int(f.integer("font_size", s->font_size, kMinFontSize, kMaxFontSize));
  return s;
}

int frame_count(const ProcessScene& scene) { return scene.frames; }

}  // namespace fcv::processvis
