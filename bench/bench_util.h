// Helpers for benchmarks that report per-item latency figures next to Google Benchmark's own.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace amaius::bench {

// Sets median_ms, p95_ms and <items>_per_s counters from per-item durations in seconds.
inline void ReportLatency(benchmark::State& state, std::vector<double> seconds,
                          const char* items = "frames") {
  if (seconds.empty()) return;
  std::sort(seconds.begin(), seconds.end());
  const auto at = [&](double q) {
    return seconds[std::min(seconds.size() - 1, static_cast<size_t>(q * (seconds.size() - 1) + 0.5))];
  };
  double total = 0;
  for (double s : seconds) total += s;
  state.counters["median_ms"] = at(0.5) * 1e3;
  state.counters["p95_ms"] = at(0.95) * 1e3;
  state.counters[std::string(items) + "_per_s"] = static_cast<double>(seconds.size()) / total;
}

inline double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace amaius::bench
