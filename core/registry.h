// String-keyed registry of techniques and their variants (as pbrt-v4 creates integrators by
// name). A variant registers itself from its own .cpp file:
//
//   FCV_REGISTER_VARIANT(twolevel_reference, "twolevel", "reference", "ray caster ...", false,
//                        [] { return std::make_unique<TwoLevelReference>(); });
#pragma once
#include "core/image.h"
#include "core/scene.h"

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

// What one frame produced.
struct RenderOutput {
  Image image;                                 // image techniques
  std::vector<double> field;                   // field techniques (RBF): values at the case's sample points
  std::map<std::string, double> counters;      // work done: voxels_processed, gaussians_evaluated, ...
  nlohmann::json details;                      // optional structured extras for the record (e.g. an encoder's trajectory)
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
};

struct TechniqueInfo {
  std::string name;
  std::string description;
};

// The seven techniques of CONTRACT.md, in order.
const std::vector<TechniqueInfo>& techniques();
bool is_technique(const std::string& name);

class VariantRegistry {
 public:
  static void add(VariantInfo info);
  static const std::vector<VariantInfo>& all();
  static std::vector<const VariantInfo*> of(const std::string& technique);
  // Throws InputError listing the known variants of the technique.
  static const VariantInfo& find(const std::string& technique, const std::string& name);
};

namespace detail {
struct VariantRegistrar {
  explicit VariantRegistrar(VariantInfo info) { VariantRegistry::add(std::move(info)); }
};
}  // namespace detail

#define FCV_REGISTER_VARIANT(id, technique, name, description, peer, factory) \
  static ::fcv::detail::VariantRegistrar fcv_variant_registrar_##id({technique, name, description, peer, factory})

}  // namespace fcv
