// Variants that must run in another process: VTK's renderers need an X display, and when fcv
// has none it runs them under `xvfb-run` in a child `fcv peer-render` (apps/fcv/peer_render.cpp).
//
// Line protocol, parent -> child on the child's stdin, child -> parent on its stdout (lines
// not starting with "fcv-peer " are ignored, so library chatter on stdout does no harm):
//   child:  fcv-peer ready <model_bytes>            after prepare()
//   parent: frame <file.exr | ->                    render one frame (and write it to the file)
//   child:  fcv-peer frame <ms> <counters as JSON>  the frame's own render time
//   parent: quit
//   child:  fcv-peer error <message>                instead of any answer; the child then exits
// The parent asks for the image of the first frame only and returns it for later frames too
// (the harness compares the warm-up frame); each later frame is still rendered by the child.
#pragma once
#include "core/registry.h"

#include <cstdio>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

namespace fcv {

// True when VTK can open a window here: $DISPLAY is set, or this is already a peer child.
bool have_display();
// The wrapper that gives a child an X server: {"xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"}.
std::vector<std::string> xvfb_prefix();
// The fcv executable a child process runs: $FCV_PEER_EXE when set (test programs that are not
// fcv), else this program (/proc/self/exe).
std::string fcv_executable();

class PeerProcess {
 public:
  // Starts argv[0] (searched on PATH) with pipes on its stdin and stdout.
  explicit PeerProcess(const std::vector<std::string>& argv);
  ~PeerProcess();
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  void send(const std::string& line);
  // The rest of the next "fcv-peer <word> ..." line after <word>; throws on "error" or when the child ends.
  std::string expect(const std::string& word);

 private:
  int pid_ = -1;
  FILE* to_child_ = nullptr;
  FILE* from_child_ = nullptr;
};

// A variant rendered by `fcv peer-render` in a child process (under xvfb-run when needed).
class OutOfProcessVariant : public Variant {
 public:
  OutOfProcessVariant(std::string technique, std::string name, bool use_xvfb);
  ~OutOfProcessVariant() override;
  void prepare(const Scene& scene, const RenderSettings& settings) override;
  RenderOutput render() override;
  std::size_t model_bytes() const override { return model_bytes_; }

 private:
  std::string technique_, name_;
  bool use_xvfb_;
  std::unique_ptr<PeerProcess> child_;
  std::string scene_json_file_, frame_file_;
  std::size_t model_bytes_ = 0;
  Image first_image_;
  bool have_image_ = false;
};

// The child's side: prepares `variant` and answers the parent's requests until "quit" or EOF.
// Returns the exit status for the child.
int serve_variant(Variant& variant, const Scene& scene, const RenderSettings& settings, std::istream& in, std::ostream& out);

// Environment variable set in a peer child (its variants render in-process).
constexpr const char* kPeerChildEnv = "FCV_PEER_CHILD";

}  // namespace fcv
