// Graphviz's overlap removal on a processvis layout problem (the peers "graphviz-prism" and
// "graphviz-vpsc", TECHNIQUES.md §6): the same boxes as nodes of a graph without edges (shape
// box, fixedsize, width and height in inches = px / 72, label empty), positioned at their anchors
// in points (1 px = 1 pt), laid out in-process by libgvc's neato in no-op mode (`neato -n`: the
// positions are taken as given, no spring layout runs) so that only the overlap removal
// (`overlap=prism` with overlap_scaling=0 and overlap_shrink=false, i.e. without first scaling
// the whole drawing up or compressing it afterwards (measured: a grid of separate boxes comes
// back shrunk to min_gap spacing otherwise), or `overlap=vpsc`) moves them, with sep="+min_gap/2" (an additive margin on every side) and
// notranslate=true (coordinates stay the screen's). Graphviz 2.42's overlap removal ignores `pin`
// and "pos=x,y!" (measured: a pinned node moves like the others), so the anchors cannot be
// pinned; Graphviz does not keep boxes on the screen either, and rounds node sizes to whole points.
#pragma once
#include "reference/processvis/layout.h"

#include <memory>
#include <string>

namespace fcv::processvis {

// Holds the Graphviz context (neato's plugin, the no-op flag); one per variant, not thread-safe.
class GraphvizOverlapRemoval {
 public:
  explicit GraphvizOverlapRemoval(std::string overlap);  // "prism" or "vpsc"
  ~GraphvizOverlapRemoval();
  GraphvizOverlapRemoval(const GraphvizOverlapRemoval&) = delete;
  GraphvizOverlapRemoval& operator=(const GraphvizOverlapRemoval&) = delete;
  // Every box of the problem, in item order, after Graphviz's overlap removal; iterations = 1
  // (one call), converged = true, the overlap and displacement measured as for every solver.
  LayoutResult layout(const LayoutProblem& problem);

 private:
  struct Context;
  std::string overlap_;
  std::unique_ptr<Context> context_;
};

}  // namespace fcv::processvis
