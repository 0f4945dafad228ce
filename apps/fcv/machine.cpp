// fcv machine [--out FILE.json] [--json] [--seconds S] [--threads N]
// This machine's description (bench/runner/machine.h, as in a result file) and two measured
// ceilings: the FMA peak (GFLOP/s of independent fused multiply-adds in the widest vector ISA
// the CPU has: one core, and all --threads cores at once; an FMA counts 2 flops) and the memory
// bandwidth (GB/s of a STREAM triad a = b + s c over arrays much larger than the caches, all
// threads; 3 arrays × 8 bytes per element moved, write-allocate traffic not counted). With them a
// record's "kernel_gflop_per_s_per_core" (octree-cpu) is a fraction of peak.
#include "apps/fcv/command.h"
#include "bench/runner/machine.h"
#include "core/files.h"
#include "core/parallel.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define FCV_MACHINE_X86 1
#endif

namespace fcv {
namespace {

using machine_clock = std::chrono::steady_clock;

// Rounds of `kChains` independent FMA chains per call: FMA latency (4-5 cycles) × 2 pipes needs
// at least 10 in flight. Returns the flops done (one FMA = 2 flops per lane).
constexpr int kPeakChains = 12;

#ifdef FCV_MACHINE_X86
__attribute__((target("avx2,fma"))) double fma_rounds_avx2(long rounds, float seed) {
  __m256 acc[kPeakChains];
  for (int k = 0; k < kPeakChains; ++k) acc[k] = _mm256_set1_ps(seed + float(k));
  const __m256 m = _mm256_set1_ps(0.999999f), a = _mm256_set1_ps(1e-7f);
  for (long r = 0; r < rounds; ++r)
#pragma GCC unroll 12
    for (int k = 0; k < kPeakChains; ++k) acc[k] = _mm256_fmadd_ps(acc[k], m, a);
  __m256 s = acc[0];
  for (int k = 1; k < kPeakChains; ++k) s = _mm256_add_ps(s, acc[k]);
  alignas(32) float out[8];
  _mm256_store_ps(out, s);
  volatile float sink = out[0];
  (void)sink;
  return double(rounds) * kPeakChains * 8 * 2;
}

__attribute__((target("avx512f"))) double fma_rounds_avx512(long rounds, float seed) {
  __m512 acc[kPeakChains];
  for (int k = 0; k < kPeakChains; ++k) acc[k] = _mm512_set1_ps(seed + float(k));
  const __m512 m = _mm512_set1_ps(0.999999f), a = _mm512_set1_ps(1e-7f);
  for (long r = 0; r < rounds; ++r)
#pragma GCC unroll 12
    for (int k = 0; k < kPeakChains; ++k) acc[k] = _mm512_fmadd_ps(acc[k], m, a);
  __m512 s = acc[0];
  for (int k = 1; k < kPeakChains; ++k) s = _mm512_add_ps(s, acc[k]);
  alignas(64) float out[16];
  _mm512_store_ps(out, s);
  volatile float sink = out[0];
  (void)sink;
  return double(rounds) * kPeakChains * 16 * 2;
}
#endif

double fma_rounds_scalar(long rounds, float seed) {
  float acc[kPeakChains];
  for (int k = 0; k < kPeakChains; ++k) acc[k] = seed + float(k);
  for (long r = 0; r < rounds; ++r)
    for (int k = 0; k < kPeakChains; ++k) acc[k] = acc[k] * 0.999999f + 1e-7f;
  volatile float sink = acc[0];
  (void)sink;
  return double(rounds) * kPeakChains * 2;
}

double fma_rounds(const std::string& isa, long rounds, float seed) {
#ifdef FCV_MACHINE_X86
  if (isa == "avx512") return fma_rounds_avx512(rounds, seed);
  if (isa == "avx2") return fma_rounds_avx2(rounds, seed);
#endif
  return fma_rounds_scalar(rounds, seed);
}

// GFLOP/s of `threads` threads running FMA rounds together for about `seconds`: the best of
// several short trials per thread (the least disturbed by other load), summed over threads.
double fma_peak(const std::string& isa, int threads, double seconds) {
  constexpr long kRounds = 1 << 20;
  std::vector<double> best(std::size_t(threads), 0.0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      const auto end = machine_clock::now() + std::chrono::duration<double>(seconds);
      do {
        const auto t0 = machine_clock::now();
        const double flops = fma_rounds(isa, kRounds, float(t));
        const double s = std::chrono::duration<double>(machine_clock::now() - t0).count();
        best[std::size_t(t)] = std::max(best[std::size_t(t)], flops / s * 1e-9);
      } while (machine_clock::now() < end);
    });
  for (auto& th : pool) th.join();
  double sum = 0;
  for (double b : best) sum += b;
  return sum;
}

// GB/s of a triad over `threads` threads, best of the trials within `seconds`.
double triad_bandwidth(int threads, double seconds, std::size_t elements) {
  std::vector<double> a(elements), b(elements, 1.0), c(elements, 2.0);
  parallel_for(0, std::size_t(threads), threads, [&](std::size_t t) {  // first touch by the thread that uses it
    const std::size_t lo = elements * t / std::size_t(threads), hi = elements * (t + 1) / std::size_t(threads);
    std::fill(a.begin() + long(lo), a.begin() + long(hi), 0.0);
  });
  double best = 0;
  const auto end = machine_clock::now() + std::chrono::duration<double>(seconds);
  int trials = 0;
  do {
    const auto t0 = machine_clock::now();
    parallel_for(0, std::size_t(threads), threads, [&](std::size_t t) {
      const std::size_t lo = elements * t / std::size_t(threads), hi = elements * (t + 1) / std::size_t(threads);
      for (std::size_t i = lo; i < hi; ++i) a[i] = b[i] + 3.0 * c[i];
    });
    const double s = std::chrono::duration<double>(machine_clock::now() - t0).count();
    best = std::max(best, 3.0 * 8.0 * double(elements) / s * 1e-9);
    ++trials;
  } while (machine_clock::now() < end || trials < 3);
  volatile double sink = a[elements / 2];
  (void)sink;
  return best;
}

struct MachineOptions {
  std::string out;
  bool json = false;
  double seconds = 1.0;
  int threads = 0;
  double memory_mib = 256;
};

void machine_command(const MachineOptions& o) {
  const int threads = resolve_threads(o.threads);
  nlohmann::json m = machine_description(o.threads);
  const std::string isa = vector_isa();
  const double per_core = fma_peak(isa, 1, o.seconds);
  const double all = threads > 1 ? fma_peak(isa, threads, o.seconds) : per_core;
  const auto elements = std::size_t(o.memory_mib * 1024 * 1024 / (3 * sizeof(double)));
  const double bandwidth = triad_bandwidth(threads, o.seconds, elements);
  nlohmann::json peak = {{"isa", isa},
                         {"flops_per_fma_lane", 2},
                         {"gflop_per_s_per_core", per_core},
                         {"gflop_per_s_all_cores", all},
                         {"threads", threads}};
  nlohmann::json memory = {{"kernel", "triad a = b + s c (double)"},
                           {"gb_per_s", bandwidth},
                           {"bytes", 3 * elements * sizeof(double)},
                           {"threads", threads}};
  nlohmann::json j = {{"machine", m}, {"fma_peak", peak}, {"memory_bandwidth", memory}};
  if (!o.out.empty()) write_text_atomically(o.out, j.dump(2) + "\n");
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  auto field = [&](const char* k) { return m.value(k, nlohmann::json()).dump(); };
  std::printf("cpu: %s (vendor %s, family %s, model %s, stepping %s)\n", m.value("cpu", std::string("?")).c_str(),
              m.value("cpu_vendor", std::string("?")).c_str(), field("cpu_family").c_str(), field("cpu_model").c_str(),
              field("cpu_stepping").c_str());
  std::printf("cores: %s physical, %s hardware threads; vector ISA: %s\n", field("cores").c_str(),
              field("hardware_threads").c_str(), isa.c_str());
  std::printf("FMA peak (%s, float): %.1f GFLOP/s per core, %.1f GFLOP/s on %d threads\n", isa.c_str(), per_core, all,
              threads);
  std::printf("memory bandwidth (triad, %.0f MiB): %.1f GB/s on %d threads\n",
              double(3 * elements * sizeof(double)) / (1024.0 * 1024.0), bandwidth, threads);
}

CommandRegistrar reg_machine(90, [](CLI::App& app) {
  auto o = std::make_shared<MachineOptions>();
  auto* c = app.add_subcommand("machine",
                               "this machine's description and measured FMA peak (GFLOP/s per core, all cores) and memory "
                               "bandwidth (GB/s)");
  c->add_option("--out", o->out, "also write the figures as JSON to this file");
  c->add_flag("--json", o->json, "print JSON instead of text");
  c->add_option("--seconds", o->seconds, "seconds per measurement (default 1)")->check(CLI::PositiveNumber);
  c->add_option("--memory-mib", o->memory_mib, "MiB of the triad's three arrays (default 256; well above the caches)")
      ->check(CLI::Range(8.0, 65536.0));
  add_threads_option(c, o->threads);
  c->callback([o] { machine_command(*o); });
});

}  // namespace
}  // namespace fcv
