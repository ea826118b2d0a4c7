#!/usr/bin/python3
"""Summary of an ingest timeline (VOXEL_INGEST_TRACE=FILE voxel ingest ..., docs/ingest.md).

Prints, for each top-level phase (the caller's spans open, materialise, range, strips, describe
and commit), its wall time, how busy each thread was inside it (the wall seconds of its innermost
spans), so that a phase where one core works and the other waits shows as one thread near 100 %
and the others near 0, and the CPU seconds each thread ran in it. From those a bound that load
does not move: a phase cannot take less wall time on CORES free cores than its busiest thread's
CPU seconds nor than all its CPU seconds over CORES (the last column; their sum is printed).
Then the seconds of every span, all threads together.
Usage: bench/scripts/ingest_trace_summary.py TRACE.tsv [CORES=2]
"""
import collections
import sys

TOP = ["open", "materialise", "range", "strips", "describe and commit"]
# Spans that contain others on the same thread (counting them too would count time twice), or wait.
OUTER = set(TOP) | {"pyramid", "write tile", "hillshade", "colour", "imagery", "hand over"}


def main(path, cores):
    spans, cpu = [], []
    for line in open(path):
        thread, start, end, phase, index, cpu_s = line.rstrip("\n").split("\t")
        spans.append((int(thread), float(start), float(end), phase, int(index)))
        cpu.append(float(cpu_s))
    threads = sorted({s[0] for s in spans})
    wall = max(s[2] for s in spans)
    print(f"{len(spans)} spans, {len(threads)} threads, {wall:.3f} s")
    print(f"{'phase':<20} {'wall s':>8} " + " ".join(f"{'thread ' + str(t):>9}" for t in threads)
          + " | CPU s " + " ".join(f"{'t' + str(t):>6}" for t in threads) + f" | {cores}-core bound")
    bound_sum = 0.0
    for top in TOP:
        for _, a, b, _, _ in [s for s in spans if s[3] == top and s[0] == 0]:
            busy = collections.Counter()
            used = collections.Counter()
            for (t, s, e, p, _), c in zip(spans, cpu):
                if p not in OUTER:
                    busy[t] += max(0.0, min(e, b) - max(s, a))
                    if a <= s < b:
                        used[t] += c
            bound = max(max(used.values(), default=0.0), sum(used.values()) / cores)
            bound_sum += bound
            cells = " ".join(f"{100 * busy[t] / max(b - a, 1e-9):8.0f}%" for t in threads)
            cpus = " ".join(f"{used[t]:6.2f}" for t in threads)
            print(f"{top:<20} {b - a:8.3f} {cells} | CPU s {cpus} | {bound:8.3f}")
    print(f"{cores}-core bound of the whole ingest: {bound_sum:.3f} s (CPU in spans: {sum(cpu_of(spans, cpu)):.3f} s)")
    total = collections.Counter()
    count = collections.Counter()
    for _, s, e, p, _ in spans:
        total[p] += e - s
        count[p] += 1
    print(f"\n{'span':<20} {'seconds':>8} {'count':>6}")
    for p, v in total.most_common():
        print(f"{p:<20} {v:8.3f} {count[p]:6d}")


def cpu_of(spans, cpu):
    return [c for (_, _, _, p, _), c in zip(spans, cpu) if p not in OUTER]


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 2)
