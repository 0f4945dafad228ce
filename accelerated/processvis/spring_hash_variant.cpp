// Variant "spring-hash" of technique "processvis" (TECHNIQUES.md §6, thesis §7.3.2), both modes:
// every frame laid out by the fast spring solver (spring_hash_solver.h: the reference's spring
// model with grid neighbour lists, adaptive annealing levels and a warm start from the previous
// frame), deterministic for any thread count. Counters: the reference's (frame_loop.h) plus
// levels, neighbour_builds and pair_tests summed over the frames.
#include "reference/processvis/frame_loop.h"
#include "accelerated/processvis/spring_hash_solver.h"

namespace fcv::processvis {
namespace {

class SpringHashVariant : public FrameLoopVariant {
 protected:
  void begin_render() override { totals_ = {}; }
  LayoutResult solve(const LayoutProblem& problem, const std::vector<Box>* warm_start) override {
    SpringHashStats stats;
    LayoutResult result = layout_spring_hash(problem, warm_start, threads_, &stats);
    totals_.levels += stats.levels;
    totals_.neighbour_builds += stats.neighbour_builds;
    totals_.pair_tests += stats.pair_tests;
    return result;
  }
  void add_counters(RenderOutput& out) override {
    out.counters["levels"] = totals_.levels;
    out.counters["neighbour_builds"] = totals_.neighbour_builds;
    out.counters["pair_tests"] = double(totals_.pair_tests);
  }

 private:
  SpringHashStats totals_;
};

}  // namespace

FCV_REGISTER_VARIANT(processvis_spring_hash, "processvis", "spring-hash",
                     "the reference's annealed springs with grid (Verlet) neighbour lists for the repulsion, adaptive annealing "
                     "levels and a warm start from the previous frame; deterministic",
                     false, [] { return std::make_unique<SpringHashVariant>(); });

}  // namespace fcv::processvis
