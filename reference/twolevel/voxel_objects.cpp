// Pre-classified voxel objects (thesis §4.5; the model is documented in voxel_objects.h): their
// validation, their binding as a two-level scene, and the reference rendering.
#include "reference/twolevel/voxel_objects.h"

#include "core/error.h"
#include "reference/twolevel/ray_caster.h"

#include <cmath>
#include <sstream>

namespace fcv {

namespace {

std::string voxel_name(const Grid& g, std::size_t v) {
  const std::size_t nx = std::size_t(g.dims[0]), ny = std::size_t(g.dims[1]);
  std::ostringstream s;
  s << "[" << v << "] (voxel " << v % nx << ", " << (v / nx) % ny << ", " << v / (nx * ny) << ")";
  return s.str();
}

bool in_unit_range(double x) { return x >= 0 && x <= 1; }  // false for NaN

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

void validate(const VoxelObjects& o, const std::string& where) {
  const Grid& g = o.grid;
  for (int a = 0; a < 3; ++a)
    if (g.dims[a] < 1 || g.dims[a] > 65535)
      fail_input(where + ": grid.dims", "expected every dimension in [1, 65535], got " + std::to_string(g.dims[a]));
  for (int a = 0; a < 3; ++a)
    if (!(g.spacing[a] > 0) || !std::isfinite(g.spacing[a]))
      fail_input(where + ": grid.spacing", "expected a finite spacing > 0, got " + number_text(g.spacing[a]));
  const std::size_t n = g.voxel_count();
  if (o.labels.size() != n)
    fail_input(where + ": labels", "expected one label per voxel (" + std::to_string(n) + "), got " +
                                       std::to_string(o.labels.size()));
  if (o.rgba.size() != n)
    fail_input(where + ": rgba", "expected one colour per voxel (" + std::to_string(n) + "), got " +
                                     std::to_string(o.rgba.size()));

  std::vector<int> object_of_label(65536, -1);
  for (std::size_t i = 0; i < o.objects.size(); ++i) {
    const ObjectStyle& s = o.objects[i];
    const std::string field = where + ": objects[" + std::to_string(i) + "]";
    if (s.label == 0) fail_input(field + ".label", "expected a label > 0 (0 is no object)");
    if (object_of_label[s.label] >= 0)
      fail_input(field + ".label", "label " + std::to_string(s.label) + " is already drawn by objects[" +
                                       std::to_string(object_of_label[s.label]) + "]");
    object_of_label[s.label] = int(i);
    if (!in_unit_range(s.opacity)) fail_input(field + ".opacity", "expected a number in [0, 1], got " + number_text(s.opacity));
    if (s.mode != LocalMode::Dvr)
      fail_input(field + ".mode", std::string("voxel objects are drawn in mode dvr, got ") + to_string(s.mode));
  }
  for (std::size_t v = 0; v < n; ++v)
    if (o.labels[v] != 0 && object_of_label[o.labels[v]] < 0)
      fail_input(where + ": labels" + voxel_name(g, v),
                 "label " + std::to_string(o.labels[v]) + " has no object (expected one of objects[].label, or 0)");
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector4f& c = o.rgba[v];
    for (int ch = 0; ch < 4; ++ch)
      if (!in_unit_range(double(c[ch])))
        fail_input(where + ": rgba" + voxel_name(g, v),
                   std::string(ch < 3 ? "expected a colour channel" : "expected an opacity") + " in [0, 1], got " +
                       number_text(double(c[ch])));
  }
}

VoxelObjectScene voxel_object_scene(const VoxelObjects& o) {
  VoxelObjectScene out;
  const std::size_t n = o.grid.voxel_count();
  std::vector<bool> present(65536, false);
  for (std::uint16_t label : o.labels) present[label] = true;
  for (ObjectStyle s : o.objects) {
    if (!present[s.label]) continue;  // draws nothing; left out so that no warning names it
    s.mode = LocalMode::Dvr;
    s.voxel_colours = true;
    out.scene.styles.push_back(std::move(s));
  }
  out.scene.object_count = out.scene.styles.size();
  out.scene.objects_given = true;
  out.scene.global = o.global;

  auto volume = std::make_shared<Volume>();
  volume->name = "voxel objects (opacity)";
  volume->grid = o.grid;
  volume->values.resize(n);
  for (std::size_t v = 0; v < n; ++v) volume->values[v] = o.rgba[v][3];
  volume->update_range();
  out.volume = std::move(volume);
  out.labels.name = "voxel objects";
  out.labels.grid = o.grid;
  out.labels.source_type = ValueType::UInt16;
  out.labels.labels = o.labels;
  out.colours = std::make_shared<const VoxelColours>(o.rgba);
  return out;
}

Image render_voxel_objects_reference(const VoxelObjects& objects, const Camera& camera, int threads,
                                     std::size_t* samples) {
  validate(objects, "voxel objects");
  VoxelObjectScene s = voxel_object_scene(objects);
  const TwoLevelRayCaster caster(std::move(s.scene), std::move(s.volume), std::move(s.labels), "voxel objects",
                                 threads, std::move(s.colours));
  return caster.render(camera, threads, samples);
}

}  // namespace fcv
