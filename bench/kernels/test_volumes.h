// Volumes and images the kernel benchmarks run on: smooth, deterministic, no data files.
#pragma once
#include "core/image.h"
#include "core/volume.h"

#include <cmath>
#include <map>
#include <memory>

namespace fcv::bench {

// One `T` per key, made by make(key) on first use and kept for the process. Google Benchmark
// calls a body several times while it sizes the iteration count: fixtures of 256^3 volumes are
// built once instead of on every call (the setup is never in the timed loop either way).
// The cache belongs to the type of `make`: pass a lambda, whose type is the call site's own.
template <class T, class Key, class Make>
const T& cached(const Key& key, Make make) {
  static std::map<Key, std::unique_ptr<T>> cache;
  auto& slot = cache[key];
  if (!slot) slot = std::make_unique<T>(make(key));
  return *slot;
}

// An n^3 Marschner-Lobb-like signal, values in [0, 1].
inline Volume smooth_volume(int n) {
  Volume v;
  v.name = "bench-smooth";
  v.grid.dims = {n, n, n};
  v.values.resize(v.grid.voxel_count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = double(i) / n - 0.5, y = double(j) / n - 0.5, z = double(k) / n - 0.5;
        const double r = std::sqrt(x * x + y * y);
        v.values[v.grid.index(i, j, k)] = float(0.5 + 0.25 * std::cos(12.0 * r) + 0.25 * std::sin(6.0 * z));
      }
  v.update_range();
  return v;
}

// A w x h RGBA gradient image; `shift` perturbs it, for error metrics.
inline Image gradient_image(int w, int h, float shift) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float u = float(x) / float(w), v = float(y) / float(h);
      img.set(x, y, {u + shift * float((x + y) % 3), v, 0.5f * (u + v), 1.0f});
    }
  return img;
}

}  // namespace fcv::bench
