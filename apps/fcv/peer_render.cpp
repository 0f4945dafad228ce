// fcv peer-render (hidden): the child side of bench/runner/peer_process.h. Renders one
// variant of a scene on request, for a parent fcv that has no X display of its own:
//   xvfb-run -a -s "-screen 0 1280x1024x24" fcv peer-render --technique T --variant V
//       --scene-json SCENE.json --scene-file ORIGINAL.json [--threads N]   (one command line)
// SCENE.json is the case's scene document (overrides applied); ORIGINAL.json anchors its
// relative paths. Requests come on stdin, answers go to stdout (see peer_process.h).
#include "apps/fcv/command.h"
#include "bench/runner/peer_process.h"
#include "core/json_fields.h"
#include "core/registry.h"

#include <cstdlib>
#include <iostream>

namespace fcv {
namespace {

struct PeerRenderOptions {
  std::string technique, variant, scene_json, scene_file;
  int threads = 0;
};

void peer_render(const PeerRenderOptions& o) {
  setenv(kPeerChildEnv, "1", 1);  // the variant renders here, it does not spawn another child
  std::unique_ptr<Variant> variant;
  Scene scene;
  try {
    scene = Scene::parse(read_json_file(o.scene_json), o.scene_file);
    variant = VariantRegistry::find(o.technique, o.variant).create();
  } catch (const std::exception& e) {
    std::cout << "fcv-peer error " << e.what() << std::endl;
    command_exit_code() = 2;
    return;
  }
  command_exit_code() = serve_variant(*variant, scene, RenderSettings{o.threads}, std::cin, std::cout);
}

CommandRegistrar reg_peer_render(200, [](CLI::App& app) {
  auto o = std::make_shared<PeerRenderOptions>();
  auto* c = app.add_subcommand("peer-render", "");  // no description: hidden from --help
  c->group("");
  c->add_option("--technique", o->technique)->required();
  c->add_option("--variant", o->variant)->required();
  c->add_option("--scene-json", o->scene_json)->required();
  c->add_option("--scene-file", o->scene_file)->required();
  add_threads_option(c, o->threads);
  c->callback([o] { peer_render(*o); });
});

}  // namespace
}  // namespace fcv
