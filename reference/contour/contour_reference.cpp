// The contour technique's reference (thesis ch. 3): the two-level ray caster of
// reference/twolevel/, whose objects default to the contour mode (thesis §2.3.3 uses
// contour rendering as one of the local modes; ch. 3 renders the whole volume with it).
#include "reference/twolevel/twolevel_reference.h"

namespace fcv {

FCV_REGISTER_VARIANT(contour_reference, "contour", "reference",
                     "ray caster of reference/twolevel with objects in contour mode (MIP, depth cue, LMIP, blend, level lines)",
                     false, [] { return make_twolevel_reference(LocalMode::Contour); });

}  // namespace fcv
