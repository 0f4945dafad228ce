// fcv pick SCENE x y [--json]: detail on demand for a parcoords scene (TECHNIQUES.md §4): the
// polyline nearest pixel (x, y) of the scene's image (0, 0 top left), with its DOI and every
// value of its row, text columns included (reference/parcoords/pick.h).
#include "apps/fcv/command.h"
#include "core/error.h"
#include "core/scene.h"
#include "reference/parcoords/pick.h"

#include <iostream>

namespace fcv {
namespace {

struct PickOptions {
  std::string scene;
  int x = 0, y = 0;
  bool json = false;
};

void run_pick(const PickOptions& o) {
  const Scene scene = Scene::load(o.scene);
  if (scene.technique != "parcoords") fail_input(o.scene, "technique: fcv pick reads parcoords scenes, got '" + scene.technique + "'");
  const parcoords::ParcoordsScene s = parcoords::load_parcoords_scene(scene, 0);
  if (o.x < 0 || o.y < 0 || o.x >= s.layout.width || o.y >= s.layout.height)
    fail_input(o.scene, "pick: pixel (" + std::to_string(o.x) + ", " + std::to_string(o.y) + ") is outside the " +
                            std::to_string(s.layout.width) + "x" + std::to_string(s.layout.height) + " image");
  const auto doi = parcoords::scene_doi(s, 0);
  const auto p = parcoords::pick_row(s, doi, o.x, o.y);
  if (!p) fail_input(o.scene, "pick: no row has both values of the gap under pixel column " + std::to_string(o.x));
  const nlohmann::json j = parcoords::pick_json(s, *p);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "row " << p->row << " (" << p->distance << " px away, DOI " << p->doi << ", gap " << j["gap"][0].get<std::string>() << " - "
            << j["gap"][1].get<std::string>() << ")\n";
  for (auto it = j["values"].begin(); it != j["values"].end(); ++it) std::cout << "  " << it.key() << ": " << it.value().dump() << "\n";
}

CommandRegistrar reg_pick(45, [](CLI::App& app) {
  auto o = std::make_shared<PickOptions>();
  auto* c = app.add_subcommand("pick", "detail on demand: the parcoords polyline nearest a pixel, with all its values");
  c->add_option("scene", o->scene, "parcoords scene file (JSON)")->required();
  c->add_option("x", o->x, "pixel column (0 = left)")->required();
  c->add_option("y", o->y, "pixel row (0 = top)")->required();
  c->add_flag("--json", o->json, "print the row as JSON");
  c->callback([o] { run_pick(*o); });
});

}  // namespace
}  // namespace fcv
