#pragma once
// Helpers every benchmark program uses: medians, CPU clocks, and `--name=value` flags taken
// out of argv before Google Benchmark sees the rest.
#include <time.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace bench_support {

/// Median of the values (0 for none).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// CPU time of the whole process (all threads), ms.
inline double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/// CPU time of the calling thread, seconds.
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The program's own flags: `int_flag("--runs=", &runs, 1)` and `string_flag("--model=",
/// &path)` register them; take(argc, argv) fills them and returns the other arguments
/// (argv[0] first) for benchmark::Initialize. An integer below its minimum is raised to it.
class Flags {
 public:
  void int_flag(const char* prefix, int* value, int minimum) { ints_.push_back({prefix, value, minimum}); }
  void string_flag(const char* prefix, std::string* value) { strings_.push_back({prefix, value}); }
  std::vector<char*> take(int argc, char** argv) const {
    std::vector<char*> rest;
    for (int a = 0; a < argc; ++a) {
      bool used = false;
      for (const auto& f : ints_)
        if (a > 0 && std::strncmp(argv[a], f.prefix, std::strlen(f.prefix)) == 0) {
          *f.value = std::max(f.minimum, std::atoi(argv[a] + std::strlen(f.prefix)));
          used = true;
        }
      for (const auto& f : strings_)
        if (a > 0 && !used && std::strncmp(argv[a], f.prefix, std::strlen(f.prefix)) == 0) {
          *f.value = argv[a] + std::strlen(f.prefix);
          used = true;
        }
      if (!used) rest.push_back(argv[a]);
    }
    return rest;
  }

 private:
  struct IntFlag {
    const char* prefix;
    int* value;
    int minimum;
  };
  struct StringFlag {
    const char* prefix;
    std::string* value;
  };
  std::vector<IntFlag> ints_;
  std::vector<StringFlag> strings_;
};

/// Google Benchmark on the arguments Flags::take left: initialise, run the registered
/// benchmarks, shut down. 2 for an argument it does not know, else 0.
inline int runBenchmarks(std::vector<char*>& args) {
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bench_support
