// The SDOF file browser's directory listing (reference/sdof/files_app.cpp: a CSV of name, size,
// modified and optionally type; ISO 8601 dates). The input is the listing; a fixed "files" scene
// (scratch_dir()/in.scene.json, 256x160, rows of 8 px: room for up to 119 files) builds the
// application over it twice, relevance by log age and by "today", and the frame must be valid
// (common/check_frame.h).
#include "common/check_frame.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::write_input("in.csv", {reinterpret_cast<const char*>(data), size});
  const nlohmann::json base = {{"technique", "sdof"}, {"dataset", "files"}, {"application", "files"}, {"image", {256, 160}},
                               {"listing", "in.csv"}, {"row_height", 8}};
  nlohmann::json age = base, today = base;
  age["relevance"] = "age";
  age["age_scale"] = "log";
  today["relevance"] = "today";
  today["now"] = "2026-12-10T09:00:00+01:00";
  fuzz::run_contract([&] { fuzz::run_application(age); });
  fuzz::run_contract([&] { fuzz::run_application(today); });
  return 0;
}
