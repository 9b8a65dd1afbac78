#pragma once
// The bench drivers' reading of how busy the shared machine was, printed next to their timings.
// No Google Benchmark dependency (unlike bench_support.h), so the plain drivers can use it.
#include <cstdio>

namespace brisance::bench {

/// The 1-minute load average from /proc/loadavg; 0 when it cannot be read.
inline double load1() {
  double l = 0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = 0;
    std::fclose(f);
  }
  return l;
}

}  // namespace brisance::bench
