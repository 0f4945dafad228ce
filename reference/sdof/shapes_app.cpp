// The "shapes" application (applications.h): procedural rectangles and discs with relevances on
// a few levels, the SDOF benchmark and conformance scene (TECHNIQUES.md §5; the layout of
// Fig. 6.5 without a data set). Everything follows from the scene's fields and the seed:
//   "count": N             random objects (default 20)
//   "levels": L            distinct relevances r = l / (L - 1), l = 0..L-1 (L = 1: all r = 1); default 8
//   "seed": S              the random stream (splitmix64), default 1
//   "kind": "rects" | "discs" | "mixed" (default "mixed": even objects rectangles, odd ones discs)
//   "size": [min, max]     side / diameter in pixels (default [8, 48]); objects' centres anywhere
//                          in the frame, so some cross its border
//   "backdrop": {"relevance": r, "blur": b}   optional: one opaque full-frame object drawn first
//                          (a checkerboard of kBackdropCell pixels under colour gradients and
//                          hashed noise: detail at every scale), e.g. the single full-image blur
//   "objects": [{"shape": "rect" | "disc", "at": [x, y] (top-left; a disc's centre), "size": [w, h]
//                (a disc: [diameter]), "color": [r, g, b, a], "relevance": r, "blur": b, "depth": z,
//                "name": "..."}]   explicit objects drawn after the random ones
// "blur" on an object (or the backdrop) sets its blur directly (Object::blur_given): the blur
// function and the cameras leave it. Discs' edges are exact area coverage, rectangles' too
// (app_drawing.h); colours are opaque, straight RGB from the hue wheel.
#include "core/error.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/applications.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace fcv::sdof {

namespace shapes_detail {

constexpr double kDefaultCount = 20, kDefaultLevels = 8, kMaxCount = 100000, kMaxLevels = 1000;
constexpr double kDefaultMinSize = 8, kDefaultMaxSize = 48;
constexpr int kBackdropCell = 16;  // the backdrop checkerboard's cell in pixels

// splitmix64: a fixed stream for a seed, the same on every platform (std distributions are not).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return int(next() % std::uint64_t(n)); }

 private:
  std::uint64_t state_;
};

// A saturated colour of hue h in [0, 1) (the hue wheel's six linear pieces).
draw::Rgba hue_colour(double h) {
  const double x = 6.0 * (h - std::floor(h));
  auto ramp = [&](double centre) { return float(std::clamp(std::abs(std::fmod(x - centre + 9.0, 6.0) - 3.0) - 1.0, 0.0, 1.0)); };
  return {ramp(0.0), ramp(2.0), ramp(4.0), 1.0f};
}

// The backdrop's pixel (x, y): a checkerboard whose tones follow a hue gradient across and a
// brightness gradient down, with hashed per-pixel noise (premultiplied, opaque).
void backdrop_pixel(float* rgba, int x, int y, int width, int height) {
  const bool dark = ((x / kBackdropCell) + (y / kBackdropCell)) % 2 == 1;
  const draw::Rgba hue = hue_colour(double(x) / double(std::max(1, width)));
  const double brightness = 0.35 + 0.6 * double(y) / double(std::max(1, height));
  std::uint64_t h = std::uint64_t(x) * 0x9E3779B1ull + std::uint64_t(y) * 0x85EBCA77ull;
  h = (h ^ (h >> 15)) * 0x2C1B3C6Dull;
  const double noise = double((h >> 8) & 0xFF) / 255.0 - 0.5;
  constexpr double kDarkTone = 0.45, kNoise = 0.1;
  for (int c = 0; c < 3; ++c)
    rgba[c] = float(std::clamp(brightness * (dark ? kDarkTone : 1.0) * (0.3 + 0.7 * hue[std::size_t(c)]) + kNoise * noise, 0.0, 1.0));
  rgba[3] = 1.0f;
}

Object backdrop_object(const JsonFields& f, int width, int height) {
  Object o;
  o.name = "backdrop";
  o.relevance = f.number("relevance", 0.0, 0.0, 1.0);
  if (f.has("blur")) {
    o.blur = f.number("blur", std::nullopt, 0.0);
    o.blur_given = true;
  }
  o.layer = Image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) backdrop_pixel(o.layer.at(x, y), x, y, width, height);
  return o;
}

// One rectangle (top-left (x, y), w x h) or disc (centre (x, y), diameter w) on its own layer.
Object shape_object(std::string name, bool disc, double x, double y, double w, double h, const draw::Rgba& colour,
                    double relevance, int frame_width, int frame_height) {
  const draw::PixelBox box = disc ? draw::pixel_box(x - w / 2, y - w / 2, x + w / 2, y + w / 2, frame_width, frame_height)
                                  : draw::pixel_box(x, y, x + w, y + h, frame_width, frame_height);
  draw::Layer layer(box);
  draw::Mask mask(box);
  if (disc)
    draw::cover_disc(mask, x, y, w / 2);
  else
    draw::cover_convex(mask, draw2d::box(x, y, x + w, y + h));
  draw::paint(layer, mask, colour);
  return draw::make_object(std::move(name), relevance, std::move(layer));
}

Object explicit_object(const JsonFields& f, std::size_t index, int frame_width, int frame_height) {
  f.warn_unknown({"shape", "at", "size", "color", "relevance", "blur", "depth", "name"});
  const bool disc = f.choice("shape", {"rect", "disc"}, "rect") == "disc";
  const auto at = f.numbers("at", 2);
  const auto size = f.numbers("size", disc ? 1 : 2);
  for (double s : size)
    if (!(s > 0)) f.fail("size", "expected sizes > 0");
  draw::Rgba colour{1.0f, 1.0f, 1.0f, 1.0f};
  if (f.has("color")) {
    const auto c = f.numbers("color", 4);
    for (double v : c)
      if (!(v >= 0 && v <= 1)) f.fail("color", "expected [r, g, b, a], each in [0, 1]");
    colour = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
  }
  const std::string name = f.string("name", (disc ? "disc-" : "rect-") + std::to_string(index));
  Object o = shape_object(name, disc, at[0], at[1], size[0], disc ? size[0] : size[1], colour,
                          f.number("relevance", 1.0, 0.0, 1.0), frame_width, frame_height);
  if (f.has("blur")) {
    o.blur = f.number("blur", std::nullopt, 0.0);
    o.blur_given = true;
  }
  o.depth = f.number("depth", 0.0, 0.0);
  return o;
}

Frame build_shapes(const Scene& scene, int /*threads*/) {
  const JsonFields f = scene.fields();
  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  const int count = int(f.integer("count", long(kDefaultCount), 0, long(kMaxCount)));
  const int levels = int(f.integer("levels", long(kDefaultLevels), 1, long(kMaxLevels)));
  const auto seed = std::uint64_t(f.integer("seed", 1, 0));
  const std::string kind = f.choice("kind", {"rects", "discs", "mixed"}, "mixed");
  double min_size = kDefaultMinSize, max_size = kDefaultMaxSize;
  if (f.has("size")) {
    const auto s = f.numbers("size", 2);
    if (!(s[0] > 0 && s[1] >= s[0])) f.fail("size", "expected [min, max] with 0 < min <= max");
    min_size = s[0];
    max_size = s[1];
  }
  if (f.has("backdrop")) frame.objects.push_back(backdrop_object(f.child("backdrop"), frame.width, frame.height));

  Random random(seed);
  for (int i = 0; i < count; ++i) {
    const bool disc = kind == "discs" || (kind == "mixed" && i % 2 == 1);
    const double w = random.uniform(min_size, max_size), h = disc ? w : random.uniform(min_size, max_size);
    const double cx = random.uniform(0.0, double(frame.width)), cy = random.uniform(0.0, double(frame.height));
    const int level = random.below(levels);
    const double relevance = levels == 1 ? 1.0 : double(level) / double(levels - 1);
    const draw::Rgba colour = hue_colour(random.uniform());
    frame.objects.push_back(shape_object((disc ? "disc-" : "rect-") + std::to_string(i), disc, disc ? cx : cx - w / 2,
                                         disc ? cy : cy - h / 2, w, h, colour, relevance, frame.width, frame.height));
  }
  if (f.has("objects")) {
    const auto objects = f.array("objects");
    for (std::size_t k = 0; k < objects.size(); ++k) frame.objects.push_back(explicit_object(objects[k], std::size_t(count) + k, frame.width, frame.height));
  }
  return frame;
}

}  // namespace shapes_detail

FCV_SDOF_APPLICATION(shapes, "shapes", shapes_detail::build_shapes);

}  // namespace fcv::sdof
