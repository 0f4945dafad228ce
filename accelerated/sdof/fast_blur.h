// The fast box filters of the sdof variants (TECHNIQUES.md §5, thesis §6.6): the same
// generalized box of size b as the reference (reference/sdof/box_filter.h: weights from
// box_weights, the canvas zero outside), computed by other means. Every function blurs a canvas
// in place; `threads` splits the work so that each output is written by one thread, so results
// do not depend on the thread count.
//
//   running sums (running_sums_variant.cpp)  cost per pixel independent of b
//   summed-area table (sat_variant.cpp)      exact integral of the piecewise-constant image
//   quarter method (quarter_variant.cpp)     the 2001 shortcut for b > 20: half resolution
//   8-bit accumulation (accum8_variant.cpp)  the 2001 frame-buffer path, with its rounding
#pragma once
#include "core/image.h"
#include "reference/sdof/sdof_frame.h"

#include <cstddef>

namespace fcv::sdof {

// The generalized box read off box_weights(b): a run of `interior` samples on each side of the
// centre (and the centre) with weight `inner` (= 1/b), then one border sample on each side with
// weight `border` (its covered fraction / b, possibly 0). b <= 1: interior 0, inner 1, border 0.
struct BoxTaps {
  int interior = 0;
  double inner = 1.0;
  double border = 0.0;
};
BoxTaps box_taps(double b);

// ---- running sums (running_sums_variant.cpp)
// Blocks of kRunningSumColumns columns (threads over blocks; the blocks are fixed, so the result
// does not depend on the thread count), both passes fused per block: each row's pass, for the
// block's columns, into a ring of the 2 m + 3 rows the column window needs, then the column
// pass one row down; every output the window sum * inner + the two border samples * border.
// The window sums are kept in double (4 channels in one 256-bit vector) and updated by one add
// and one subtract per pixel, so their drift stays below ~2 n 2^-53 of the largest window sum
// for a line of n pixels; each pass rounds once to float. Against box_blur_reference (which
// rounds once): |error| <= 2 FLT_EPSILON max|canvas| (kRunningSumsErrorUlps). A block's row
// pass starts its window sum afresh (2 m + 1 adds per row): 6% of a row's work at b = 64.
constexpr int kRunningSumColumns = 512;
constexpr double kRunningSumsErrorUlps = 2.0;
void box_blur_running_sums(Image& canvas, double b, int threads);

// Frame composition with shared canvases (running-sums variants): objects of the same b, which
// are adjacent in composition_order, blurred together on one canvas.
//   Disjoint: a group takes the next object of its b only when that object's grown layer
//     overlaps no member's and the group's bounding canvas has at most kGroupOverheadPixels
//     more pixels than the members' canvases together (a canvas's fixed cost — allocation,
//     thread start-up, the padding of every line — is about that many pixels' blur, so small
//     neighbours are cheaper together). The blur is linear and the members' blurred supports
//     are disjoint, so the frame equals compose_frame's up to float rounding.
//   PerBlur: every object of one b on one canvas (their bounding box), blurred once. Where
//     objects of equal b overlap this differs from the reference: it gives blur(A over B), the
//     reference blur(A) over blur(B) (the same colour sums, different alpha coverage).
constexpr std::size_t kGroupOverheadPixels = 4096;
enum class Grouping { Disjoint, PerBlur };
struct GroupingStats {
  std::size_t canvases = 0;         // blurs run
  std::size_t canvas_pixels = 0;    // pixels blurred, all canvases together
  std::size_t grouped_objects = 0;  // objects that shared a canvas with an earlier one
};
Image compose_frame_grouped(const Frame& frame, const BoxBlur& blur, Grouping grouping, GroupingStats* stats = nullptr);

// ---- summed-area table (sat_variant.cpp)
// A double table of (w + 1) x (h + 1) cumulative sums; each output is the integral over its
// b x b square, the table interpolated bilinearly at the square's corners (the integral of a
// piecewise-constant image is piecewise bilinear), divided by b^2: the generalized box exactly,
// for any b. |error| <= FLT_EPSILON max|canvas| + the table's cancellation (~(w h) 2^-52 max|canvas| / b^2).
constexpr double kSatErrorUlps = 1.0;
void box_blur_sat(Image& canvas, double b, int threads);

// ---- the quarter method (quarter_variant.cpp; thesis §6.6, TECHNIQUES.md §5)
// For b > kQuarterMinBlur: the canvas averaged over 2 x 2 blocks (x1/4 area, zero past an odd
// edge), blurred with b / 2 by running sums, and upscaled bilinearly (low-resolution sample
// centres at 2 i + 1, clamped at the edges). For b <= kQuarterMinBlur: the running sums.
constexpr double kQuarterMinBlur = 20.0;
void box_blur_quarter(Image& canvas, double b, int threads);

// ---- 8-bit accumulation (accum8_variant.cpp; thesis §6.6: the 2001 frame-buffer path)
// The canvas quantized to 8 bits (round to nearest), then per pass (rows, then columns) the
// layer's shifted copies weighted and accumulated in an 8-bit buffer as the blending hardware
// did: each weighted copy truncated to a whole level before it is added, sums saturating at
// 255. For b <= kAccum8DirectMaxBlur every tap is a copy (direct); for larger b, auxiliary sums
// of kAccum8AuxiliaryTaps consecutive taps (each quarter-weighted copy truncated) are built
// first and their shifted copies accumulated with the group's weight (truncated again). The
// result is the 8-bit buffer read back as float (level / 255).
constexpr double kAccum8DirectMaxBlur = 4.0;
constexpr int kAccum8AuxiliaryTaps = 4;
constexpr int kAccum8Levels = 256;
void box_blur_accum8(Image& canvas, double b, int threads);
// The interior output level of a constant 8-bit image of `level` after both passes.
int accum8_constant_level(int level, double b);
// The fraction of the 256 grey levels that remain distinct (on a constant image) after the
// 8-bit accumulation with size b: 1 = none lost.
double accum8_levels_kept(double b);

}  // namespace fcv::sdof
