// The SDOF cameras (TECHNIQUES.md §5, thesis §6.3.3, Fig. 6.4), on the thin-lens model. A lens
// of diameter D and focal length f images a point at distance z from the lens at
// z_image = f z / (z - f) (1/f = 1/z + 1/z_image). With the image plane placed for the focus
// distance z_focus, the point's cone of light of base D meets the plane in a circle whose
// diameter follows from similar triangles, D |z_image - z_image(z_focus)| / z_image:
//
//   eq. 6.1   b = coc(z, z_focus) = D f |z - z_focus| / (z (z_focus - f))      (lens units)
//
// times `pixels_per_unit` (image-plane units to pixels) for a blur diameter in pixels.
//  - 2D photo-realistic camera: focused at one z_focus; an object with intended blur b is
//    placed at the depth z of eq. 6.2, the inverse of 6.1 for z. With k = b (z_focus - f) / (D f)
//    (b in lens units) the two branches are
//      behind the focus plane (z > z_focus):   z = z_focus / (1 - k), possible only for k < 1
//                                              (the blur of z -> infinity is D f / (z_focus - f));
//      in front of it (z < z_focus):           z = z_focus / (1 + k), possible while z > f.
//    The 2D camera uses "behind" by default (context recedes behind the sharp plane, as in
//    Fig. 6.1's photograph). Under perspective projection an object at z appears scaled by
//    z_focus / z relative to the focus plane; the rescaling factor z / z_focus cancels it.
//  - 3D adaptive camera: every object point keeps its depth z and the focus distance changes
//    per point (eq. 6.3 = 6.1; eq. 6.4 its inverse for z_focus). With a = b z / (D f):
//      object behind the focus plane (z_focus < z):  z_focus = (z + a f) / (1 + a), always > f;
//      object in front of it (z_focus > z):          z_focus = (z - a f) / (1 - a), only for a < 1.
//    The adaptive camera uses "behind" by default (always solvable).
// Impossible parameters throw InputError naming `where` and the parameter.
#pragma once
#include "core/json_fields.h"

#include <string>

namespace fcv::sdof {

struct ThinLens {
  double diameter = 1.0;         // D, lens units
  double focal_length = 1.0;     // f, lens units
  double pixels_per_unit = 1.0;  // image-plane units to pixels
};

// Which side of the focus plane the object lies on.
enum class FocusSide { Behind, Front };

// InputError("<where>: diameter ...") unless D > 0, f > 0, pixels_per_unit > 0 (all finite).
void check_lens(const ThinLens& lens, const std::string& where);

// eq. 6.1: the blur diameter in pixels of a point at depth z with the camera focused at z_focus
// (both > f, else InputError naming `where`).
double blur_at_depth(const ThinLens& lens, double z, double z_focus, const std::string& where);
// eq. 6.2: the depth z on `side` of z_focus at which the blur is b pixels (b >= 0); InputError
// when the lens cannot make b there.
double depth_for_blur(const ThinLens& lens, double b, double z_focus, FocusSide side, const std::string& where);
// eq. 6.4: the focus distance that gives a point at depth z (> f) the blur b pixels, the point
// lying on `side` of the focus plane; InputError when impossible.
double focus_for_blur(const ThinLens& lens, double b, double z, FocusSide side, const std::string& where);
// The perspective rescaling that cancels the depth effect of placing an object at z: z / z_focus.
double perspective_rescale(double z, double z_focus);

// A scene's "lens" object: {"model": "2d" | "3d", "diameter": D, "focal_length": f,
// "pixels_per_unit": p, "focus": z_focus (2d; > f), "side": "behind" | "front"}.
struct LensCamera {
  enum class Model { Photo2D, Adaptive3D } model = Model::Photo2D;
  ThinLens lens;
  double focus = 2.0;  // z_focus of the 2D camera
  FocusSide side = FocusSide::Behind;
};
LensCamera parse_lens(const JsonFields& lens);

}  // namespace fcv::sdof
