#include "ingest_trace.hpp"

#include <time.h>
#include <atomic>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <vector>

namespace voxel::ingest_detail {

namespace {

struct Span {
  int thread;
  double start, end;
  const char* phase;
  int index;
  double cpu;
};

struct Trace {
  const char* file = std::getenv("VOXEL_INGEST_TRACE");
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::mutex mutex;
  std::vector<Span> spans;
  std::atomic<int> threads{0};
  double now() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

Trace& trace() {
  static Trace t;
  return t;
}

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

bool tracing() {
  static const bool on = trace().file != nullptr && *trace().file != '\0';
  return on;
}

int thread_number() {
  thread_local const int n = trace().threads.fetch_add(1);
  return n;
}

}  // namespace

TraceSpan::TraceSpan(const char* phase, int index) : phase_(phase), index_(index) {
  if (!tracing()) return;
  thread_number();  // numbered in order of first span: the caller's first
  start_ = trace().now();
  cpu_start_ = thread_cpu_s();
}

TraceSpan::~TraceSpan() {
  if (start_ < 0) return;
  Trace& t = trace();
  const double end = t.now(), cpu = thread_cpu_s() - cpu_start_;
  std::lock_guard lock(t.mutex);
  t.spans.push_back({thread_number(), start_, end, phase_, index_, cpu});
}

void write_trace() {
  if (!tracing()) return;
  Trace& t = trace();
  std::lock_guard lock(t.mutex);
  if (FILE* f = std::fopen(t.file, "w")) {
    for (const Span& s : t.spans)
      std::fprintf(f, "%d\t%.6f\t%.6f\t%s\t%d\t%.6f\n", s.thread, s.start, s.end, s.phase, s.index, s.cpu);
    std::fclose(f);
  }
  t.spans.clear();
}

}  // namespace voxel::ingest_detail
