// Kernel benchmarks templated over variants, in the style of Open VKL's benchmark suite
// (testing/benchmark_suite/compute_sample.h): a family's timed body is one function template
// over a variant type, and each variant type brings
//   static constexpr const char* name;   // the benchmark's name part
//   static constexpr ItemCost cost;      // bytes and flops of one item (0: not known)
// plus whatever the body calls on it. The family registers the body once per variant and per
// input (volume size, batch size, ...), so every variant runs the same code around its kernel,
// and the benchmark names read "<family>/<variant>[/<sub-variant>]/<input>".
//
// To add a variant: write its type next to the others in its family's file and add it to the
// family's Variants<...> list; nothing else changes.
#pragma once
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <type_traits>

namespace fcv::bench {

// The work of one item, for the counters; 0 where it is not known (no counter then).
struct ItemCost {
  double bytes = 0;  // bytes the kernel reads and writes per item
  double flops = 0;  // floating-point operations per item (an FMA counts 2, a division or square root 1)
};

// A list of variant types.
template <class... V>
struct Variants {};

// Calls f(std::type_identity<V>{}) for each variant V of the list, in order.
template <class... V, class F>
void for_each_variant(Variants<V...>, F&& f) {
  (f(std::type_identity<V>{}), ...);
}

// Registers `body` as "<name>" (Google Benchmark appends "/<input>" for each ->Arg(input)).
inline benchmark::internal::Benchmark* register_body(const std::string& name, void (*body)(benchmark::State&)) {
  return benchmark::RegisterBenchmark(name.c_str(), body);
}

// After the timing loop: items/s, and bytes/s and FLOP/s where `cost` knows them, for
// `items` items per iteration.
inline void set_counters(benchmark::State& state, double items, ItemCost cost) {
  state.SetItemsProcessed(std::int64_t(double(state.iterations()) * items));
  if (cost.bytes > 0) state.SetBytesProcessed(std::int64_t(double(state.iterations()) * items * cost.bytes));
  if (cost.flops > 0)
    state.counters["FLOP/s"] = benchmark::Counter(items * cost.flops, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace fcv::bench
