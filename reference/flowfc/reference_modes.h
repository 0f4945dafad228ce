// The flowfc reference variant's renderers of the part-2 modes (thesis ch. 4 §4.4, TECHNIQUES.md
// §3, second half): each mode's reference is a Variant of its own, registered by the file that
// implements it, and the technique's one "reference" variant (flowfc_reference.cpp) hands a scene
// of that mode to it. So the modes' files stay apart and none of them edits the others.
//   "streamlines"  interest-dependent evenly spaced streamlines (streamlines.h), output polylines
//   "trace"        streamlines from given seeds, no separation test (the peers' mode), polylines
//   "isosurface"   the iso voxels of gradient-dependent isosurfaces and triplets, output grid
//   "render"       every mapping as objects of a two-level scene, drawn by the ray caster, image
#pragma once
#include "core/registry.h"

#include <functional>
#include <memory>
#include <string>

namespace fcv::flowfc {

using ModeVariantFactory = std::function<std::unique_ptr<Variant>()>;

// Registers the reference of `mode` (once per mode: a second registration is a logic_error).
void register_reference_mode(const std::string& mode, ModeVariantFactory factory);
// The reference of `mode`, or null when no file registered one.
std::unique_ptr<Variant> make_reference_for_mode(const std::string& mode);

namespace detail {
struct ReferenceModeRegistrar {
  ReferenceModeRegistrar(const std::string& mode, ModeVariantFactory factory) { register_reference_mode(mode, std::move(factory)); }
};
}  // namespace detail

// FCV_FLOWFC_REFERENCE_MODE(streamlines, "streamlines", [] { return std::make_unique<StreamlinesReference>(); });
#define FCV_FLOWFC_REFERENCE_MODE(id, mode, factory) \
  static ::fcv::flowfc::detail::ReferenceModeRegistrar fcv_flowfc_reference_mode_##id(mode, factory)

}  // namespace fcv::flowfc
