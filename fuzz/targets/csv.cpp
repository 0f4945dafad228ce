// CSV tables (read_csv): empty fields as errors and as missing values; the second read declares
// the first column numeric when the header has one.
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.csv", {reinterpret_cast<const char*>(data), size});
  std::string first;
  fuzz::run_contract([&] {
    Table t = read_csv(path, {}, EmptyField::Error);
    fuzz::check_data(Data(t));
    if (!t.columns.empty()) first = t.columns.front().name;
  });
  fuzz::run_contract([&] {
    fuzz::check_data(Data(read_csv(path, first.empty() ? std::vector<std::string>{} : std::vector<std::string>{first}, EmptyField::Missing)));
  });
  return 0;
}
