// Regressions of the faults the fuzz targets found in processvis's readers (fuzz/README.md,
// reports/reliability.md): each input is also in the corpus (fuzz/corpus/<target>/reg-*), and
// every reg-* input of the process_description and process_stream targets is read back here
// under the targets' contract (an object or an InputError, nothing else).
#include "core/error.h"
#include "reference/processvis/process_model.h"
#include "tests/common/input_error.h"
#include "tests/processvis/processvis_test_util.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fcv::processvis_fuzz_regressions {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_files::fresh_test_dir;
using testing_files::slurp;
using testing_files::write_file;

const fs::path kCorpus = fs::path(FCV_SOURCE_ROOT) / "fuzz" / "corpus";

// A sensor without "anchor": parse_sensor read it with json::at, whose out_of_range escaped as
// no InputError (reg-sensor-without-anchor).
TEST(ProcessvisFuzzRegressions, SensorWithoutAnchorIsAnInputError) {
  const fs::path dir = fresh_test_dir("processvis");
  write_file(dir / "d.json", slurp(kCorpus / "process_description" / "reg-sensor-without-anchor"));
  EXPECT_THAT(input_error([&] { processvis::read_process_description(dir / "d.json"); }),
              HasSubstr("d.json: sensors[1].anchor: missing required field"));
}

// A group without "sensors": process_sensor_list read it with json::at (reg-group-without-sensors,
// a mutant of the seed "instruments" in its first seconds).
TEST(ProcessvisFuzzRegressions, GroupWithoutSensorsIsAnInputError) {
  const fs::path dir = fresh_test_dir("processvis");
  write_file(dir / "d.json", slurp(kCorpus / "process_description" / "reg-group-without-sensors"));
  EXPECT_THAT(input_error([&] { processvis::read_process_description(dir / "d.json"); }),
              HasSubstr("d.json: groups[0].sensors: missing required field"));
}

// A procedural event without "sensor" (json::at again), and a sensor id "s<k>" whose k overflows
// int (std::stoi's out_of_range): both escaped as no InputError (the scene target's
// reg-event-without-sensor and reg-event-sensor-id-overflow; found reading the code beside the
// first two).
TEST(ProcessvisFuzzRegressions, ProceduralEventSensorMissingOrHugeIsAnInputError) {
  for (const char* name : {"reg-event-without-sensor", "reg-event-sensor-id-overflow"}) {
    const nlohmann::json j = nlohmann::json::parse(slurp(kCorpus / "scene" / name));
    EXPECT_THAT(input_error([&] { test::pv_load(j, "e.json"); }), HasSubstr("e.json: process.procedural.events[0].sensor")) << name;
  }
  nlohmann::json ok = nlohmann::json::parse(slurp(kCorpus / "scene" / "reg-event-sensor-id-overflow"));
  ok["process"]["procedural"]["events"][0]["sensor"] = "s3";  // the control: the last of 4 sensors
  EXPECT_EQ(test::pv_load(ok)->description.sensors.size(), 4u);
}

// Every reg-* input of the processvis targets under their contract (as fuzz/targets/process_*.cpp run them).
TEST(ProcessvisFuzzRegressions, RegressionInputsAreObjectsOrInputErrors) {
  const fs::path dir = fresh_test_dir("processvis");
  const processvis::ProcessDescription plant =
      processvis::read_process_description(fs::path(FCV_SOURCE_ROOT) / "scenes" / "processvis" / "plant_process.json");
  int inputs = 0;
  for (const char* target : {"process_description", "process_stream"}) {
    for (const fs::path& input : testing_files::fuzz_regression_inputs(target)) {
      ++inputs;
      write_file(dir / "in", slurp(input));
      try {
        if (std::string(target) == "process_description") (void)processvis::read_process_description(dir / "in");
        else (void)processvis::read_process_stream(dir / "in", plant);
      } catch (const InputError&) {
      } catch (const std::exception& x) {
        ADD_FAILURE() << input << ": not an InputError: " << x.what();
      }
    }
  }
  EXPECT_GE(inputs, 1);
}

}  // namespace fcv::processvis_fuzz_regressions
