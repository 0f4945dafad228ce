// Float RGBA images. Colour is premultiplied by alpha (the result of compositing over a
// transparent black background), linear, one float per channel.
#pragma once
#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace fcv {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  // row-major from the top row, RGBA interleaved

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h) * 4, 0.0f) {}

  float* at(int x, int y) { return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
  const float* at(int x, int y) const { return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
  Eigen::Vector4f rgba(int x, int y) const { const float* p = at(x, y); return {p[0], p[1], p[2], p[3]}; }
  void set(int x, int y, const Eigen::Vector4f& c) { float* p = at(x, y); for (int i = 0; i < 4; ++i) p[i] = c[i]; }
  std::size_t bytes() const { return pixels.size() * sizeof(float); }
};

// Writes PNG (8-bit, values clamped to [0,1]) or EXR (32-bit float) by the file's extension,
// atomically (a temporary file renamed into place). Throws InputError for another extension.
void write_image(const Image& image, const std::filesystem::path& path);
// Reads any format OpenImageIO reads, as float RGBA (missing alpha = 1).
Image read_image(const std::filesystem::path& path);

}  // namespace fcv
