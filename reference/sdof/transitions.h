// SDOF's animated transitions and auto focus (TECHNIQUES.md §5, thesis §6.5.2): a change of
// relevance is animated between the old and the new blur diameter b, not between relevances
// (the blur function jumps at the threshold: r just above t is sharp, just below it blurred by
// s, so an animation in r would jump), and after a timeout the auto focus takes every b to 0.
// Both are functions of the time t since the change, one frame per t:
//   transition: b(t) = b_old + (b_new - b_old) e(t / T)              for t in [0, T], b_new after
//   auto focus: b(t) * (1 - e((t - T0) / T1))                         from T0 on, 0 after T0 + T1
// with e the easing on [0, 1] (linear u, or smoothstep 3u² - 2u³: no jerk at either end).
#pragma once

namespace fcv::sdof {

enum class Easing { Linear, Smoothstep };

// e(u) for u clamped to [0, 1].
double ease(Easing easing, double u);

struct Transition {
  double duration_s = 1.0;  // T > 0
  Easing easing = Easing::Smoothstep;
};
// The blur at time t of an object going from b_old to b_new.
double transition_blur(double b_old, double b_new, double time_s, const Transition& transition);

struct Autofocus {
  double timeout_s = 3.0;   // T0 >= 0: how long the relevance display stays
  double duration_s = 0.5;  // T1 >= 0: how long the blur takes to go (0: at once)
  Easing easing = Easing::Smoothstep;
};
// The factor in [0, 1] the auto focus leaves of every blur at time t (1 before the timeout).
double autofocus_factor(double time_s, const Autofocus& autofocus);

}  // namespace fcv::sdof
