// Peers "graphviz-prism" and "graphviz-vpsc" of technique "processvis", mode "layout" only
// (TECHNIQUES.md §6): every frame's boxes placed by Graphviz's overlap removal from their anchors
// (graphviz_layout.h: neato -n, overlap=prism / vpsc, in-process through libgvc). Graphviz starts
// every frame from the anchors (it takes no previous layout). Counters: the reference's
// (frame_loop.h); iterations = 1 per frame (one Graphviz call).
#include "reference/processvis/frame_loop.h"
#include "accelerated/processvis/graphviz_layout.h"

namespace fcv::processvis {
namespace {

class GraphvizPeer : public FrameLoopVariant {
 public:
  explicit GraphvizPeer(const char* overlap) : removal_(overlap) {}

 protected:
  LayoutResult solve(const LayoutProblem& problem, const std::vector<Box>*) override { return removal_.layout(problem); }

 private:
  GraphvizOverlapRemoval removal_;
};

const std::vector<std::string> kGraphvizModes = {"layout"};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(processvis_graphviz_prism, "processvis", "graphviz-prism",
                               "Graphviz 2.42 neato -n overlap=prism (overlap_scaling=0, overlap_shrink=false, sep=+min_gap/2) on the same boxes, "
                               "in-process through libgvc",
                               true, kGraphvizModes, [] { return std::make_unique<GraphvizPeer>("prism"); });
FCV_REGISTER_VARIANT_FOR_MODES(processvis_graphviz_vpsc, "processvis", "graphviz-vpsc",
                               "Graphviz 2.42 neato -n overlap=vpsc (sep=+min_gap/2) on the same boxes, in-process through libgvc",
                               true, kGraphvizModes, [] { return std::make_unique<GraphvizPeer>("vpsc"); });

}  // namespace fcv::processvis
