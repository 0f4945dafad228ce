// Encoding as a measured case (the RBF paper's results table, §7): technique "rbf" scenes with
// "mode": "encode" (scenes/rbf/README.md) have two variants of their own.
//  - "input": the data set's own values at its points, the exact field; the case's reference
//    ("reference": "input" in the suite).
//  - "encoder": encodes the data set with the scene's encoder options in every frame (so the
//    frame time is the encoding time) and returns the model's full sum at the same points, so
//    the record's error is the encoding error relative to the input's value range. Counters:
//    rbfs, rounds, input_points, input_bytes, lm_rejected, tolerance_met; "details" holds the
//    encoder's error-vs-count trajectory and its stop reason. The record's error against "input"
//    is the very measure the tolerance bounds (full sums at every input point, relative to the
//    input's range), so a case budget of <criterion>_rel_max = tolerance (bench/suites/rbf.json)
//    fails exactly the encodings that stopped short of it (tolerance_met = 0).
// The rendering variants of "rbf" reject "mode": "encode", and these two reject the others.
#include "core/registry.h"
#include "reference/rbf/rbf_scene.h"
#include "datasets/registry.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/scalar_points.h"

#include <memory>

namespace fcv::rbf {

namespace {

// The scene's points, after checking that the scene asks for encoding.
ScalarPoints encode_case_points(const Scene& scene, const char* variant) {
  const JsonFields f = scene.fields();
  if (f.string("mode", std::string("slices")) != "encode")
    f.fail("mode", std::string("variant \"") + variant + "\" measures encoding: expected \"mode\": \"encode\"");
  const auto data = load_dataset_cached(scene.dataset);
  return points_from_dataset(*data, f.string("attribute", std::string()));
}

class InputField : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings&) override { points_ = encode_case_points(scene, "input"); }
  RenderOutput render() override {
    RenderOutput out;
    out.field = points_.values;
    out.counters["input_points"] = double(points_.size());
    return out;
  }
  std::size_t model_bytes() const override { return points_.source_bytes; }

 private:
  ScalarPoints points_;
};

class Encoder : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    points_ = encode_case_points(scene, "encoder");
    options_ = encoder_options_from(scene.fields());
    options_.threads = settings.threads;
    options_.validate();
  }

  RenderOutput render() override {
    const EncodeResult result = encode(points_, options_);
    model_bytes_ = result.model.bytes();
    RenderOutput out;
    out.field = result.model.evaluate(points_.positions, options_.threads);
    out.counters["rbfs"] = double(result.model.size());
    out.counters["rounds"] = double(result.trajectory.size() - 1);
    out.counters["input_points"] = double(points_.size());
    out.counters["input_bytes"] = double(points_.source_bytes);
    out.counters["lm_rejected"] = double(result.lm_rejected);
    out.counters["tolerance_met"] = result.tolerance_met ? 1 : 0;
    out.details = {{"trajectory", result.model.extra.at("trajectory")},
                   {"encoder", result.model.extra.at("encoder")},
                   {"stop_reason", result.stop_reason}};
    return out;
  }

  std::size_t model_bytes() const override { return model_bytes_; }

 private:
  ScalarPoints points_;
  EncoderOptions options_;
  std::size_t model_bytes_ = 0;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(rbf_input, "rbf", "input",
                     "\"mode\": \"encode\" only: the data set's own values at its points (the reference of encoding cases)", false,
                     kRbfEncodeModes, [] { return std::make_unique<InputField>(); });
FCV_REGISTER_VARIANT_FOR_MODES(rbf_encoder, "rbf", "encoder",
                     "\"mode\": \"encode\" only: the encoder of reference/rbf/encoder.h; time = encoding, error = model vs input",
                     false, kRbfEncodeModes, [] { return std::make_unique<Encoder>(); });

}  // namespace fcv::rbf
