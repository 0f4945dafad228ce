// Graphviz overlap removal in-process (graphviz_layout.h): one graph per call, freed with
// gvFreeLayout / agclose; nothing is rendered (no output to stdout).
#include "accelerated/processvis/graphviz_layout.h"

#include "core/error.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <dlfcn.h>

#include <cstdio>
#include <string>
#include <vector>

namespace fcv::processvis {
namespace graphviz_detail {

constexpr double kPointsPerInch = 72;  // Graphviz sizes nodes in inches, positions in points (= px here)

std::string format_number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// Graphviz's C API takes `char*` for names and values it does not modify.
char* chars(std::string& s) { return s.data(); }

// neato's plugin calls its own exported functions through the global symbol scope, where a
// library loaded with fcv comes first: librttopo (VTK -> GDAL -> SpatiaLite) also exports
// `normalize`, and neato's overlap removal then calls that one and moves nothing. Loading the
// plugin first with RTLD_DEEPBIND binds its references to its own definitions; libltdl's later
// dlopen of the same file returns this handle. (The sanitizers refuse RTLD_DEEPBIND: there the
// self-check below reports the peer unavailable.)
void bind_neato_plugin_to_itself() {
#if !defined(__SANITIZE_ADDRESS__)
  static void* const handle = [] {
    void* h = nullptr;
    for (const char* name : {"/libgvplugin_neato_layout.so.6", "/libgvplugin_neato_layout.so"}) {
      h = dlopen((std::string(FCV_GRAPHVIZ_PLUGIN_DIR) + name).c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
      if (h) break;
    }
    return h;
  }();
  (void)handle;  // kept loaded for the life of the process
#endif
}

}  // namespace graphviz_detail

struct GraphvizOverlapRemoval::Context {
  GVC_t* gvc = nullptr;
};

GraphvizOverlapRemoval::GraphvizOverlapRemoval(std::string overlap) : overlap_(std::move(overlap)), context_(std::make_unique<Context>()) {
  graphviz_detail::bind_neato_plugin_to_itself();
  agseterr(AGERR);  // warnings off; errors still reach stderr
  context_->gvc = gvContext();
  if (!context_->gvc) throw PeerUnavailable("graphviz: gvContext failed (install libgraphviz-dev: scripts/install-deps.sh)");
  // `neato -n`: node positions are given (in points), neato runs no layout of its own, only the
  // overlap removal. gvParseArgs is Graphviz's own way to pass command-line flags in-process.
  std::string program = "neato", no_op = "-n";
  char* argv[] = {graphviz_detail::chars(program), graphviz_detail::chars(no_op), nullptr};
  gvParseArgs(context_->gvc, 2, argv);
  // Self-check: two boxes on one anchor must come apart.
  LayoutProblem probe;
  probe.items = {{"a", 100, 100, 72, 72}, {"b", 110, 100, 72, 72}};
  if (layout(probe).overlap_area > 0) {
    throw PeerUnavailable("graphviz: neato's overlap removal leaves two overlapping boxes in place (a library loaded with fcv "
                          "exports a symbol neato's plugin binds to, e.g. librttopo's `normalize`; RTLD_DEEPBIND is unavailable "
                          "under the sanitizers)");
  }
}

GraphvizOverlapRemoval::~GraphvizOverlapRemoval() {
  if (context_ && context_->gvc) gvFreeContext(context_->gvc);
}

LayoutResult GraphvizOverlapRemoval::layout(const LayoutProblem& problem) {
  using graphviz_detail::chars;
  using graphviz_detail::format_number;
  std::string graph_name = "layout";
  Agraph_t* graph = agopen(chars(graph_name), Agundirected, nullptr);
  auto graph_attr = [&](std::string key, std::string value) { agattr(graph, AGRAPH, chars(key), chars(value)); };
  auto node_attr = [&](std::string key, std::string value) { agattr(graph, AGNODE, chars(key), chars(value)); };
  graph_attr("overlap", overlap_);
  graph_attr("overlap_scaling", "0");
  graph_attr("overlap_shrink", "false");  // no compression pass after the removal: keep the anchors
  graph_attr("sep", "+" + format_number(0.5 * problem.params.min_gap));
  graph_attr("notranslate", "true");
  node_attr("shape", "box");
  node_attr("fixedsize", "true");
  node_attr("label", "");
  node_attr("width", "1");
  node_attr("height", "1");
  node_attr("pos", "");

  std::vector<Agnode_t*> nodes(problem.items.size());
  std::string width_key = "width", height_key = "height", pos_key = "pos";
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const LayoutItem& item = problem.items[i];
    std::string name = "n" + std::to_string(i);  // ids may repeat or hold characters Graphviz parses
    nodes[i] = agnode(graph, chars(name), 1);
    std::string w = format_number(item.width / graphviz_detail::kPointsPerInch);
    std::string h = format_number(item.height / graphviz_detail::kPointsPerInch);
    std::string pos = format_number(item.anchor_x) + "," + format_number(item.anchor_y);
    agset(nodes[i], chars(width_key), chars(w));
    agset(nodes[i], chars(height_key), chars(h));
    agset(nodes[i], chars(pos_key), chars(pos));
  }
  const int status = gvLayout(context_->gvc, graph, "neato");
  LayoutResult result;
  result.feasible = layout_feasible(problem);
  if (status == 0) {
    result.boxes.resize(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const LayoutItem& item = problem.items[i];
      const double cx = ND_coord(nodes[i]).x, cy = ND_coord(nodes[i]).y;
      result.boxes[i] = {item.id, cx - 0.5 * item.width, cy - 0.5 * item.height, cx + 0.5 * item.width, cy + 0.5 * item.height};
    }
    gvFreeLayout(context_->gvc, graph);
  }
  agclose(graph);
  if (status != 0) throw PeerUnavailable("graphviz: neato layout failed (overlap=" + overlap_ + ")");
  result.iterations = 1;
  result.converged = true;
  measure_layout(problem, result);
  return result;
}

}  // namespace fcv::processvis
