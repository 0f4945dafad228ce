// SCRATCH (to be removed): prints encoder trajectories.
#include "reference/rbf/encoder.h"
#include "tests/rbf/synthetic.h"
#include <gtest/gtest.h>
#include <cstdio>
#include <cstdlib>
namespace fcv::rbf {
TEST(DISABLED_Trace, Run) {
  const char* which = std::getenv("TRACE");
  std::string w = which ? which : "smooth";
  ScalarPoints pts;
  if (w == "gauss") { const Model t = test::three_gaussians(); pts = test::grid_points(20,20,20,1.0,[&](const Eigen::Vector3d& x){return t.evaluate(x);}); }
  else pts = test::grid_points(18,16,14,1.0,test::smooth_field);
  EncoderOptions opt;
  opt.tolerance = std::getenv("TOL") ? std::atof(std::getenv("TOL")) : 0.005;
  opt.max_rbfs = std::getenv("MAXR") ? std::atoi(std::getenv("MAXR")) : 2000;
  if (std::getenv("MEAN")) opt.centres = CentrePlacement::WeightedMean;
  opt.progress = [](const RoundReport& r) { std::printf("round %d: %zu rbfs rms %.5f max %.4f t %.2f +%zu lmrej %zu rcond %.2e ridge %.1e %s\n", r.round, r.rbfs, r.error.rms_rel, r.error.max_rel, r.seconds, r.added, r.lm_rejected, r.rcond, r.ridge, r.lm_failure.c_str()); };
  auto r = encode(pts, opt);
  for (std::size_t i = 0; i < r.model.size() && i < 40; ++i) std::printf("  c %.3f %.3f %.3f s %.4f w %.4f\n", r.model.centers[i].x(), r.model.centers[i].y(), r.model.centers[i].z(), r.model.widths[i], r.model.weights[i]);
  double mw=0; for (double w : r.model.weights) mw = std::max(mw, std::abs(w)); std::printf("max|w| %g\n", mw);
  std::printf("final %zu rms %.6f max %.6f bias %.4f %s\n", r.model.size(), r.model.error.rms_rel, r.model.error.max_rel, r.model.bias, r.stop_reason.c_str());
}
}
