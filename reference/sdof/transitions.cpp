// Transitions in b and the auto focus (transitions.h; thesis §6.5.2).
#include "reference/sdof/transitions.h"

#include <algorithm>

namespace fcv::sdof {

double ease(Easing easing, double u) {
  u = std::clamp(u, 0.0, 1.0);
  return easing == Easing::Linear ? u : u * u * (3.0 - 2.0 * u);
}

double transition_blur(double b_old, double b_new, double time_s, const Transition& transition) {
  if (time_s >= transition.duration_s) return b_new;  // exactly the new display, whatever the rounding
  return b_old + (b_new - b_old) * ease(transition.easing, time_s / transition.duration_s);
}

double autofocus_factor(double time_s, const Autofocus& autofocus) {
  if (time_s < autofocus.timeout_s) return 1.0;
  if (autofocus.duration_s <= 0) return 0.0;
  return 1.0 - ease(autofocus.easing, (time_s - autofocus.timeout_s) / autofocus.duration_s);
}

}  // namespace fcv::sdof
