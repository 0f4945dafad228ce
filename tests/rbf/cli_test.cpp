// `fcv encode` end to end: exit statuses and the model file it writes.
#include "core/files.h"
#include "core/json_fields.h"
#include "reference/rbf/rbf_model.h"
#include "tests/rbf/synthetic.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace fcv::rbf {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

Outcome fcv(const std::string& args) {
  // Per process: ctest runs these tests in parallel processes.
  const fs::path log = fs::path(FCV_TEST_TMP) / ("rbf_cli-" + std::to_string(::getpid()) + ".log");
  const std::string command = std::string("\"") + FCV_EXE + "\" " + args + " > \"" + log.string() + "\" 2>&1";
  Outcome r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.output = read_text_file(log);
  return r;
}

class EncodeCommand : public ::testing::Test {
 protected:
  fs::path dir = fs::path(FCV_TEST_TMP) / ("rbf_cli-" + std::to_string(::getpid()));
  fs::path volume;

  void SetUp() override {
    fs::create_directories(dir);
    // A 16^3 float volume holding two Gaussians: an NRRD header with a raw data file.
    volume = dir / "blobs.nhdr";
    Model truth;
    truth.bias = 0.5;
    truth.add({5, 6, 7}, 2.0, 3.0);
    truth.add({11, 9, 8}, 1.5, -2.0);
    std::vector<float> values;
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) values.push_back(float(truth.evaluate(Eigen::Vector3d(i, j, k))));
    std::ofstream raw(dir / "blobs.raw", std::ios::binary);
    raw.write(reinterpret_cast<const char*>(values.data()), std::streamsize(values.size() * sizeof(float)));
    raw.close();
    write_text_atomically(volume,
                          "NRRD0004\ntype: float\ndimension: 3\nsizes: 16 16 16\nspacings: 1 1 1\n"
                          "endian: little\nencoding: raw\ndata file: blobs.raw\n");
  }
};

TEST_F(EncodeCommand, WritesAModelMeetingTheTolerance) {
  const fs::path out = dir / "blobs.json";
  fs::remove(out);
  const Outcome r = fcv("encode \"" + volume.string() + "\" --tolerance 0.001 --threads 2 --out \"" + out.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("encode: round 0: 0 RBFs"));
  EXPECT_THAT(r.output, HasSubstr("tolerance met"));
  const Model m = read_model(out);
  EXPECT_LE(m.error.rms_rel, 0.001);
  EXPECT_EQ(m.input.points, 4096u);
  EXPECT_TRUE(m.extra.contains("trajectory"));
  EXPECT_EQ(m.extra["encoder"]["tolerance_met"], true);
}

TEST_F(EncodeCommand, BadUsageAndBadInputExitWithStatus2) {
  const std::string out = " --out \"" + (dir / "never.json").string() + "\"";
  Outcome r = fcv("encode \"" + volume.string() + "\" --tolerance 0" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--tolerance"));
  r = fcv("encode \"" + volume.string() + "\" --tolerance -0.5" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  r = fcv("encode \"" + volume.string() + "\" --max-rbfs 0" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--max-rbfs"));
  r = fcv("encode \"" + volume.string() + "\" --max-error 0" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  r = fcv("encode \"" + volume.string() + "\" --basis cubic" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  r = fcv("encode \"" + volume.string() + "\"");  // no --out
  EXPECT_EQ(r.status, 2) << r.output;

  const fs::path broken = dir / "broken.nhdr";
  write_text_atomically(broken, "NRRD0004\ntype: float\ndimension: 3\nsizes: 16 16\nencoding: raw\ndata file: blobs.raw\n");
  r = fcv("encode \"" + broken.string() + "\"" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("broken.nhdr"));
  r = fcv("encode \"" + (dir / "missing.nhdr").string() + "\"" + out);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "never.json"));
}

TEST_F(EncodeCommand, EncodingSceneMeasuresTheEncoderAgainstTheInput) {
  // "mode": "encode" scenes: reference "input" (the data), variant "encoder"; the record's error
  // is the model's error at the input points, its counters the encoder's.
  const fs::path scene = dir / "encode.json";
  write_text_atomically(scene, R"({ "technique": "rbf", "mode": "encode", "reference": "input",
    "dataset": {"path": "blobs.nhdr"}, "tolerance": 0.01, "criterion": "mean" })");
  const fs::path metrics = dir / "encode-metrics.json";
  fs::remove(metrics);
  const Outcome r = fcv("render \"" + scene.string() + "\" --variant encoder --metrics \"" + metrics.string() + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json rec = read_json_file(metrics);
  EXPECT_EQ(rec["variant"], "encoder");
  EXPECT_LE(rec["error"]["mean_rel"].get<double>(), 0.01);
  EXPECT_GT(rec["error"]["mean_rel"].get<double>(), 0.0);
  EXPECT_GE(rec["error"]["rms_rel"].get<double>(), rec["error"]["mean_rel"].get<double>());
  EXPECT_EQ(rec["counters"]["input_points"].get<double>(), 4096);
  EXPECT_EQ(rec["counters"]["tolerance_met"].get<double>(), 1);
  const auto& trajectory = rec["details"]["trajectory"];
  ASSERT_GE(trajectory.size(), 2u);
  EXPECT_EQ(trajectory.back()["rbfs"].get<double>(), rec["counters"]["rbfs"].get<double>());
  EXPECT_EQ(rec["model_bytes"].get<std::size_t>(), std::size_t(rec["counters"]["rbfs"].get<double>()) * 20 + 4);

  // A rendering variant on an encoding scene, and the encoder on a rendering scene: clear errors.
  Outcome bad = fcv("render \"" + scene.string() + "\" --variant octree-cpu");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("mode"));
  const fs::path slices = dir / "slices.json";
  write_text_atomically(slices, R"({ "technique": "rbf", "mode": "slices", "dataset": {"path": "blobs.nhdr"}, "tolerance": 0.01 })");
  bad = fcv("render \"" + slices.string() + "\" --variant encoder");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("expected \"mode\": \"encode\""));
}

TEST_F(EncodeCommand, ToleranceNotReachedWithinMaxRbfsExitsWith1AndStillWritesTheModel) {
  const fs::path out = dir / "capped.json";
  fs::remove(out);
  const Outcome r = fcv("encode \"" + volume.string() + "\" --tolerance 1e-9 --max-rbfs 1 --out \"" + out.string() + "\"");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("tolerance not met"));
  EXPECT_EQ(read_model(out).size(), 1u);
}

}  // namespace
}  // namespace fcv::rbf
