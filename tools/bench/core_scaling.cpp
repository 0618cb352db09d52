// What two threads can get on this machine at all, as the yardstick for the parallel
// figures in the README: the same work on one thread and on two (each thread its own
// copy), for work bound by arithmetic and for work bound by memory (independent random
// reads over 256 MB per thread, as a max-flow or Dijkstra over millions of tets does).
//
//   sealdec_core_scaling [--runs N]
//
// Prints, per kind of work, the throughput of two threads over one (median of the runs).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

namespace {

/// xorshift64: registers only.
double arithmetic(long steps) {
  std::uint64_t x = 88172645463325252ull;
  double sum = 0;
  for (long i = 0; i < steps; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    sum += static_cast<double>(x & 1023);
  }
  return sum;
}

/// Reads at addresses from a linear congruential sequence: independent loads, so the
/// memory system, not one load's latency, is the limit.
double randomReads(const std::vector<std::uint32_t>& table, long reads) {
  std::uint64_t x = 1;
  double sum = 0;
  for (long i = 0; i < reads; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    sum += table[(x >> 20) % table.size()];
  }
  return sum;
}

/// Seconds for `threads` threads each running job(t) once.
template <class Job>
double timeThreads(int threads, Job job) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(job, t);
  for (std::thread& t : pool) t.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Throughput of two threads over one, for arithmetic and for random memory reads"};
  int runs = 3;
  app.add_option("--runs", runs, "Runs of each measurement; the median counts")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<std::vector<std::uint32_t>> tables(2, std::vector<std::uint32_t>(std::size_t{64} << 20, 1));
  std::vector<double> sink(2);
  struct Kind {
    const char* name;
    std::function<void(int)> job;
  };
  const Kind kinds[] = {
      {"arithmetic", [&](int t) { sink[t] = arithmetic(1'000'000'000L); }},
      {"random reads over 256 MB", [&](int t) { sink[t] = randomReads(tables[t], 50'000'000L); }},
  };
  std::printf("| work | 1 thread s | 2 threads s (twice the work) | throughput 2 / 1 |\n|---|---:|---:|---:|\n");
  for (const Kind& kind : kinds) {
    std::vector<double> one, two;
    for (int r = 0; r < runs; ++r) {
      one.push_back(timeThreads(1, kind.job));
      two.push_back(timeThreads(2, kind.job));
    }
    const double a = median(one), b = median(two);
    std::printf("| %s | %.2f | %.2f | %.2f |\n", kind.name, a, b, 2 * a / b);
  }
  return sink[0] + sink[1] > 0 ? 0 : 1;
}
