// The reference variant of the twolevel and contour techniques (core/registry.h): loads the
// scene's data, binds a TwoLevelRayCaster and renders one frame per render() call.
#pragma once
#include "core/registry.h"
#include "reference/twolevel/twolevel_scene.h"

#include <memory>

namespace fcv {

// `default_mode`: the local mode of objects that name none (dvr for twolevel, contour for contour).
std::unique_ptr<Variant> make_twolevel_reference(LocalMode default_mode);

}  // namespace fcv
