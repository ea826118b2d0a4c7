#pragma once
// A timeline of one ingest, for finding what runs on one core while the others wait:
// VOXEL_INGEST_TRACE=FILE makes every TraceSpan record (thread, start, end, phase), and
// write_trace() writes them to FILE at the end of the ingest as tab-separated lines
// "thread start_s end_s phase index cpu_s" (seconds since the first span; threads numbered in
// order of their first span, so 0 is the caller; index: the level or strip, -1 when none; cpu_s:
// the CPU time the thread ran inside the span, CLOCK_THREAD_CPUTIME_ID, which a loaded machine
// does not inflate as it does the wall times).
// Without the variable a span costs one relaxed load. Not a contract: a tool for docs/ingest.md.
namespace voxel::ingest_detail {

class TraceSpan {
 public:
  // `phase` must outlive the ingest (a string literal).
  explicit TraceSpan(const char* phase, int index = -1);
  ~TraceSpan();
  TraceSpan(const TraceSpan&) = delete;
  TraceSpan& operator=(const TraceSpan&) = delete;

 private:
  const char* phase_;
  int index_;
  double start_ = -1;  // < 0: not tracing
  double cpu_start_ = 0;
};

// Writes the spans recorded so far to VOXEL_INGEST_TRACE's file and forgets them; nothing without it.
void write_trace();

}  // namespace voxel::ingest_detail
