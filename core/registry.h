// String-keyed registry of techniques and their variants (as pbrt-v4 creates integrators by
// name). A variant registers itself from its own .cpp file:
//
//   FCV_REGISTER_VARIANT(twolevel_reference, "twolevel", "reference", "ray caster ...", false,
//                        [] { return std::make_unique<TwoLevelReference>(); });
#pragma once
#include "core/geometry.h"
#include "core/image.h"
#include "core/mesh.h"
#include "core/scene.h"
#include "core/voxel_grid.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fcv {

struct RenderSettings {
  int threads = 0;  // 0 = all cores; results must not depend on it
};

// What one frame produced: one (or more) of the output kinds of bench/runner/output_kinds.h,
// each compared against the reference's with that kind's error metrics.
struct RenderOutput {
  Image image;                                 // "image": premultiplied linear RGBA
  std::vector<double> field;                   // "field" (RBF): values at the case's sample points
  std::vector<double> rows;                    // "rows": one value per table row or mesh cell (a DOI column)
  std::string rows_name = "doi";               // the column name `rows` is written under
  // When `rows` are a mesh's cells (or points): that mesh, so that `fcv render --out x.vtu` writes
  // it with `rows` as an attribute (ParaView opens it); null for rows of a table.
  std::shared_ptr<const Mesh> rows_mesh;
  bool rows_at_points = false;
  VoxelGrid grid;                              // "grid": a mesh resampled to voxels (cell per voxel, attributes, DOI)
  std::vector<Polyline> polylines;             // "polylines": streamlines and other lines
  std::vector<Box> boxes;                      // "boxes": a layout
  std::map<std::string, double> counters;      // work done: voxels_processed, gaussians_evaluated, ...
  nlohmann::json details;                      // optional structured extras for the record (e.g. an encoder's trajectory)
  std::string code_path;                       // what actually ran ("opencl: <device>", "cpu"); empty = the variant's only path
  std::string fallback;                        // non-empty: the variant did not run its own path, and why (the record fails
                                               // unless the scene says "allow_fallback": true)
};

class Variant {
 public:
  virtual ~Variant() = default;
  // Untimed set-up: load data, build acceleration structures. Throws InputError on bad scenes.
  virtual void prepare(const Scene& scene, const RenderSettings& settings) = 0;
  // One timed frame.
  virtual RenderOutput render() = 0;
  // Memory of the representation the variant renders from.
  virtual std::size_t model_bytes() const = 0;
};

struct VariantInfo {
  std::string technique;
  std::string name;
  std::string description;
  bool peer = false;  // implemented by someone else's library
  std::function<std::unique_ptr<Variant>()> create;
  std::vector<std::string> modes;  // the technique's modes this variant renders; empty = every mode
  bool accepts(const std::string& mode) const;
};

// A small case with a known answer that every variant of a technique must pass (the conformance
// test, tests/conformance): the scene, and the budget against the technique's reference.
struct ConformanceCase {
  std::string name;
  nlohmann::json scene;                          // a scene document ("technique" is filled in)
  nlohmann::json budget = nlohmann::json::object();
  // Variants whose output may differ between 1 and 2 threads (peers that are not deterministic),
  // with the budget the 2-thread output must meet against the 1-thread one; every other variant
  // must give bit-identical output.
  std::map<std::string, nlohmann::json> thread_tolerance;
  // Variants that compute a related but different answer (a peer that interpolates the input
  // data instead of evaluating the model), with their own budget against the reference.
  std::map<std::string, nlohmann::json> variant_budget;
};

// One mode of a technique: the scene's "mode" value, the output kinds its records compare
// (bench/runner/output_kinds.h) and its reference variant.
struct ModeInfo {
  std::string name;
  std::vector<std::string> outputs;
  std::string reference = "reference";
};

// What a technique is, registered from its own folder (reference/<t>/technique.cpp) with
// FCV_REGISTER_TECHNIQUE; `fcv list techniques` shows the registered ones that have variants.
struct TechniqueInfo {
  std::string name;
  std::string description;
  std::vector<ModeInfo> modes;                  // the first is the default when a scene names no "mode"
  std::vector<std::string> report_counters;     // counters the report's tables show, most telling first
  std::string report_section;                   // reports/fcv_report/sections/<name>.py; empty = the technique's name
  std::vector<ConformanceCase> conformance;     // small cases with known answers
  std::string chapter;                          // where it is described ("thesis ch. 2", "TECHNIQUES.md §1")

  const ModeInfo* mode(const std::string& name) const;
  // The mode a scene document asks for: its "mode" field, else the first mode. InputError naming
  // `file` and "mode" when the technique has no such mode.
  const ModeInfo& mode_of(const nlohmann::json& scene, const std::string& file) const;
  nlohmann::json to_json() const;               // for result files and `fcv list techniques --json`
};

class TechniqueRegistry {
 public:
  static void add(TechniqueInfo info);
  // Registered techniques, in the contract's order (CONTRACT.md "Technique names"), then by name.
  static const std::vector<TechniqueInfo>& all();
  static const TechniqueInfo* find(const std::string& name);
  // Throws InputError naming the registered techniques.
  static const TechniqueInfo& get(const std::string& name);
};

class VariantRegistry {
 public:
  static void add(VariantInfo info);
  static const std::vector<VariantInfo>& all();
  static std::vector<const VariantInfo*> of(const std::string& technique);
  // The variants of the technique that render `mode`.
  static std::vector<const VariantInfo*> of(const std::string& technique, const std::string& mode);
  // Throws InputError listing the known variants of the technique.
  static const VariantInfo& find(const std::string& technique, const std::string& name);
};

namespace detail {
struct VariantRegistrar {
  explicit VariantRegistrar(VariantInfo info) { VariantRegistry::add(std::move(info)); }
};
struct TechniqueRegistrar {
  explicit TechniqueRegistrar(TechniqueInfo info) { TechniqueRegistry::add(std::move(info)); }
};
}  // namespace detail

#define FCV_REGISTER_VARIANT(id, technique, name, description, peer, factory) \
  static ::fcv::detail::VariantRegistrar fcv_variant_registrar_##id({technique, name, description, peer, factory, {}})
// A variant that renders only some of its technique's modes.
#define FCV_REGISTER_VARIANT_FOR_MODES(id, technique, name, description, peer, modes, factory) \
  static ::fcv::detail::VariantRegistrar fcv_variant_registrar_##id({technique, name, description, peer, factory, modes})
// FCV_REGISTER_TECHNIQUE(twolevel, [] { fcv::TechniqueInfo t; t.name = "twolevel"; ...; return t; }());
#define FCV_REGISTER_TECHNIQUE(id, info) static ::fcv::detail::TechniqueRegistrar fcv_technique_registrar_##id(info)

}  // namespace fcv
