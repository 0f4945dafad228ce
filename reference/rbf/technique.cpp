// The rbf technique's descriptor (core/registry.h): RBF encoding of scalar fields and
// octree-accelerated reconstruction (VisSym 2004, TECHNIQUES.md §7), and its conformance
// cases: a small Gaussian blob encoded when the scene is loaded, rendered as slices.
#include "core/registry.h"

namespace fcv {
namespace {

TechniqueInfo rbf_technique() {
  TechniqueInfo t;
  t.name = "rbf";
  t.description = "RBF encoding of structured and unstructured data, octree-accelerated reconstruction (CPU and OpenCL) against the full RBF sum";
  t.chapter = "VisSym 2004 RBF paper; TECHNIQUES.md §7";
  t.modes = {{"slices", {"field", "image"}, "reference"},
             {"plane", {"field", "image"}, "reference"},
             {"iso", {"field", "image"}, "reference"},
             {"encode", {"field"}, "input"}};
  t.report_counters = {"gaussians_evaluated", "fragments", "rbfs"};
  // The octree's error is below epsilon in total ("bound": "total", scenes/rbf/README.md), relative
  // to the input's range: max_rel <= epsilon is the budget the maths gives.
  const nlohmann::json blob = {{"technique", "rbf"},
                               {"dataset", "gaussian-blob:size=16,sigma=3"},
                               {"tolerance", 0.05},
                               {"mode", "slices"},
                               {"slices", 8},
                               {"octree", {{"bound", "total"}, {"epsilon", 0.001}, {"max_rbfs_per_cell", 8}}},
                               {"camera", {{"azimuth", 30}, {"elevation", 20}}},
                               {"image", {32, 32}}};
  // Encoding: the encoder meets its tolerance against the input values (the "input" reference).
  const nlohmann::json encode = {{"technique", "rbf"}, {"mode", "encode"}, {"dataset", "gaussian-blob:size=16,sigma=3"},
                                 {"tolerance", 0.05}, {"criterion", "rms"}};
  // The vtk-gaussian peer interpolates the input points (not the model): it differs from the
  // model's full sum by about the encoding tolerance (0.05 RMS).
  t.conformance = {{"blob-slices", blob, {{"max_rel_max", 0.001}}, {}, {{"vtk-gaussian", {{"rms_rel_max", 0.06}}}}},
                   {"blob-encode", encode, {{"rms_rel_max", 0.05}}, {}, {}}};
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(rbf, rbf_technique());

}  // namespace fcv
