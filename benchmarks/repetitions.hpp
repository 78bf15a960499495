#pragma once
// How the cfmpc benchmarks repeat: 5 repetitions in µs, aggregates only, with the max and min of
// the repetitions beside Google Benchmark's mean, median and spread (benchmarks/README.md).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace cfmpc::bench {

inline void statistics(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
  b->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); });
  b->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
}

// 0, 1 and 2 contacts, as the paper's rates are given.
inline void contactCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("contacts")->Arg(0)->Arg(1)->Arg(2);
  statistics(b);
}

}  // namespace cfmpc::bench
