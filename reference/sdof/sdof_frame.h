// The SDOF frame model shared by every sdof variant (TECHNIQUES.md §5, thesis §6.3): objects,
// each on its own premultiplied RGBA layer with a relevance r and a blur diameter b; the blur
// function of Fig. 6.3 and its per-image calibration (§6.5.1); the layer canvases a box filter
// of size b writes; and the layered composition (§6.4.2: blurred context first, sharp over).
//
// Border rule: the frame is all there is. Outside the frame, and outside an object's layer,
// the layer is transparent (zero), so a box filter reaching past the frame edge averages in
// zeros (OpenCV's BORDER_CONSTANT with 0). An object at the border keeps the part of its blur
// that falls inside the frame.
#pragma once
#include "core/image.h"

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fcv::sdof {

// Fig. 6.3: b = 0 for r >= t; below t the blur starts at the step height s and rises
// linearly to b_max at r = 0: b(r) = s + (t - r) / t * (b_max - s).
struct BlurFunction {
  double threshold = 0.5;   // t in (0, 1]: objects at least this relevant are sharp
  double step = 2.0;        // s > 0: the smallest blur distinguishable from sharp (§6.5.1 a)
  double max_blur = 16.0;   // b_max >= s: the blur of r = 0
  double blur(double relevance) const;
};

// §6.5.1 b): the smallest distinguishable blur difference `min_difference`, adapted per image
// to the relevances present: the blur function's slope is raised (b_max grown, at most to
// `max_blur_limit`) until every two distinct relevances below t get blurs at least
// min_difference apart; the returned function is `user` when that already holds.
BlurFunction calibrate(const BlurFunction& user, double min_difference, double max_blur_limit,
                       const std::vector<double>& relevances);

// One object of the frame: its layer covers frame pixels [x0, x0 + layer.width) x
// [y0, y0 + layer.height) (it may extend past the frame; those pixels are dropped).
struct Object {
  std::string name;
  double relevance = 1.0;   // r in [0, 1]
  double blur = 0.0;        // b, box filter size in pixels (0 = sharp)
  double depth = 0.0;       // distance from the lens (3D scenes and the 2D camera's placement); 0 = none
  int x0 = 0, y0 = 0;
  Image layer;              // premultiplied linear RGBA
  bool blur_given = false;  // the scene gave `blur` directly (sdof_scene.h): no blur function or camera changes it
  bool background = false;  // the application's backdrop (a page, the chess board, the map's land): drawn first
};

struct Frame {
  int width = 0, height = 0;
  std::vector<Object> objects;          // the application's drawing order
};

// How far a box filter of size b reaches beyond a pixel: the box [-b/2, b/2] around a pixel
// centre meets the pixel at offset k iff k - 1/2 < b/2, so the reach is ceil((b - 1) / 2), and
// 0 for b <= 1 (2.5 -> 1, 3 -> 1, 3.7 -> 2). box_weights(b) has 2 blur_reach(b) + 1 entries.
int blur_reach(double b);

// A layer grown by `pad` pixels on each side and clipped to the frame: the canvas a blur of
// that reach writes in place. Pixels outside the object's layer are zero.
struct Canvas {
  int x0 = 0, y0 = 0;
  Image image;
};
Canvas grown_layer(const Object& object, int frame_width, int frame_height, int pad);

// Premultiplied `over` of a canvas onto the frame image: dst = src + (1 - src_a) dst.
void composite_over(Image& frame, const Canvas& canvas);

// The composition order: the backdrops first (in the application's order), then the other
// objects by decreasing blur, ties in the application's order (§6.4.2: blurred context first,
// sharp objects over it; a sharp backdrop drawn after them would hide the blurred context).
std::vector<std::size_t> composition_order(const Frame& frame);

// A box filter of size b applied in place to a canvas whose outside is zero.
using BoxBlur = std::function<void(Image& canvas, double b)>;

// The whole SDOF frame: every object in composition order, grown by blur_reach(b), blurred by
// `blur` (skipped for b == 0) and composited over the frame, on a transparent background.
Image compose_frame(const Frame& frame, const BoxBlur& blur);

// The same, showing each blurred object's canvas before and after its blur to `inspect` (for
// measurements such as blur_spill; not called for sharp objects).
using CanvasInspector = std::function<void(std::size_t object, const Canvas& sharp, const Canvas& blurred)>;
Image compose_frame(const Frame& frame, const BoxBlur& blur, const CanvasInspector& inspect);

// "Blurring needs space" (thesis §6.4.2): where a blurred object's alpha goes. `footprint` counts,
// per frame pixel, the objects whose sharp layer covers it (alpha > 0; footprint_counts).
//  - own_mass: the object's sharp alpha summed over the frame;
//  - outside_mass: its blurred alpha on pixels its sharp layer does not cover;
//  - neighbour_mass: the part of outside_mass on pixels other objects' sharp layers cover (the
//    blur spread over its neighbours).
struct BlurSpill {
  double own_mass = 0, outside_mass = 0, neighbour_mass = 0;
};
// The counters every sdof variant records for a frame: objects, distinct_blurs, max_blur, and
// blurred_pixels (the canvas pixels the variant blurred, which it counts as it goes).
void add_frame_counters(const Frame& frame, double blurred_pixels, std::map<std::string, double>& counters);

std::vector<int> footprint_counts(const Frame& frame);
BlurSpill blur_spill(const Canvas& sharp, const Canvas& blurred, const std::vector<int>& footprint, int frame_width);

}  // namespace fcv::sdof
