// The SDOF cameras on the thin-lens model (cameras.h; thesis §6.3.3, eq. 6.1-6.4).
#include "reference/sdof/cameras.h"

#include "core/error.h"

#include <cmath>
#include <cstdio>

namespace fcv::sdof {

namespace cameras_detail {

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void check_beyond_focal_length(const ThinLens& lens, double z, const char* name, const std::string& where) {
  if (!(std::isfinite(z) && z > lens.focal_length))
    fail_input(where, std::string(name) + " = " + number_text(z) + " must exceed the focal length f = " + number_text(lens.focal_length) +
                          " (a thin lens images only points beyond f)");
}

void check_blur(double b, const std::string& where) {
  if (!(std::isfinite(b) && b >= 0)) fail_input(where, "blur b = " + number_text(b) + " must be finite and >= 0");
}

}  // namespace cameras_detail

using cameras_detail::check_beyond_focal_length;
using cameras_detail::check_blur;
using cameras_detail::number_text;

void check_lens(const ThinLens& lens, const std::string& where) {
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) fail_input(where, std::string(name) + ": expected a number > 0, got " + number_text(v));
  };
  positive(lens.diameter, "diameter");
  positive(lens.focal_length, "focal_length");
  positive(lens.pixels_per_unit, "pixels_per_unit");
}

double blur_at_depth(const ThinLens& lens, double z, double z_focus, const std::string& where) {
  check_beyond_focal_length(lens, z, "depth z", where);
  check_beyond_focal_length(lens, z_focus, "focus z_focus", where);
  const double D = lens.diameter, f = lens.focal_length;
  return lens.pixels_per_unit * D * f * std::abs(z - z_focus) / (z * (z_focus - f));
}

double depth_for_blur(const ThinLens& lens, double b, double z_focus, FocusSide side, const std::string& where) {
  check_blur(b, where);
  check_beyond_focal_length(lens, z_focus, "focus z_focus", where);
  const double D = lens.diameter, f = lens.focal_length;
  const double k = (b / lens.pixels_per_unit) * (z_focus - f) / (D * f);
  if (side == FocusSide::Behind) {
    if (!(k < 1.0))
      fail_input(where, "blur b = " + number_text(b) + " px is beyond what the lens makes behind the focus plane (less than " +
                            number_text(lens.pixels_per_unit * D * f / (z_focus - f)) + " px at infinity)");
    return z_focus / (1.0 - k);
  }
  const double z = z_focus / (1.0 + k);
  if (!(z > f))
    fail_input(where, "blur b = " + number_text(b) + " px needs a depth " + number_text(z) + " in front of the focus plane, not beyond f = " +
                          number_text(f));
  return z;
}

double focus_for_blur(const ThinLens& lens, double b, double z, FocusSide side, const std::string& where) {
  check_blur(b, where);
  check_beyond_focal_length(lens, z, "depth z", where);
  const double D = lens.diameter, f = lens.focal_length;
  const double a = (b / lens.pixels_per_unit) * z / (D * f);
  if (side == FocusSide::Behind) return (z + a * f) / (1.0 + a);
  if (!(a < 1.0))
    fail_input(where, "blur b = " + number_text(b) + " px at depth " + number_text(z) + " is beyond what focusing behind the object makes (less than " +
                          number_text(lens.pixels_per_unit * D * f / z) + " px)");
  return (z - a * f) / (1.0 - a);
}

double perspective_rescale(double z, double z_focus) { return z / z_focus; }

LensCamera parse_lens(const JsonFields& f) {
  f.warn_unknown({"model", "diameter", "focal_length", "pixels_per_unit", "focus", "side"});
  LensCamera c;
  c.model = f.choice("model", {"2d", "3d"}) == "3d" ? LensCamera::Model::Adaptive3D : LensCamera::Model::Photo2D;
  c.lens.diameter = f.number("diameter", std::nullopt);
  if (!(c.lens.diameter > 0)) f.fail("diameter", "expected a lens diameter D > 0");
  c.lens.focal_length = f.number("focal_length", std::nullopt);
  if (!(c.lens.focal_length > 0)) f.fail("focal_length", "expected a focal length f > 0");
  c.lens.pixels_per_unit = f.number("pixels_per_unit", 1.0);
  if (!(c.lens.pixels_per_unit > 0)) f.fail("pixels_per_unit", "expected a number > 0");
  c.side = f.choice("side", {"behind", "front"}, "behind") == "front" ? FocusSide::Front : FocusSide::Behind;
  if (c.model == LensCamera::Model::Photo2D) {
    c.focus = f.number("focus", std::nullopt);
    if (!(c.focus > c.lens.focal_length)) f.fail("focus", "expected a focus distance > focal_length (" + number_text(c.lens.focal_length) + ")");
  }
  return c;
}

}  // namespace fcv::sdof
