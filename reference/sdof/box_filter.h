// The generalized box filter of size b (TECHNIQUES.md §5, thesis §6.6): the mean of the
// piecewise-constant image over a b x b square centred on each pixel centre, separable, for
// non-integer b by weighting the border samples. In 1D, sample k (offset from the centre)
// gets weight |[k - 1/2, k + 1/2] ∩ [-b/2, b/2]| / b: whole interior samples 1/b, the two
// border samples the covered fraction of their pixel over b. b <= 1 is the identity (the
// centre sample covers the whole box). Outside the canvas the image is zero (sdof_frame.h).
#pragma once
#include "core/image.h"

#include <vector>

namespace fcv::sdof {

// The 1D weights for offsets -reach..reach (reach = blur_reach(b)), summing to 1; {1} for b <= 1.
std::vector<double> box_weights(double b);

// The reference: the separable generalized box of size b in place, every output a direct
// weighted sum in double over its 2 reach + 1 samples per pass (cost grows with b).
// Single-threaded.
void box_blur_reference(Image& canvas, double b);
// The same on up to `threads` threads (rows, then columns, each output written by one thread:
// bit-identical to box_blur_reference for every thread count).
void box_blur_reference_parallel(Image& canvas, double b, int threads);

}  // namespace fcv::sdof
