#!/usr/bin/python3
"""Summary of an ingest timeline (VOXEL_INGEST_TRACE=FILE voxel ingest ..., docs/ingest.md).

Prints, for each top-level phase (the caller's spans open, materialise, range, strips, describe
and commit), its wall time and how busy each thread was inside it (the seconds of its innermost
spans), so that a phase where one core works and the other waits shows as one thread near 100 %
and the others near 0. Then the seconds of every phase, all threads together.
Usage: bench/scripts/ingest_trace_summary.py TRACE.tsv
"""
import collections
import sys

TOP = ["open", "materialise", "range", "strips", "describe and commit"]
# Spans that contain others on the same thread (counting them too would count time twice), or wait.
OUTER = set(TOP) | {"pyramid", "write tile", "hillshade", "colour", "imagery", "hand over"}


def main(path):
    spans = []
    for line in open(path):
        thread, start, end, phase, index = line.rstrip("\n").split("\t")
        spans.append((int(thread), float(start), float(end), phase, int(index)))
    threads = sorted({s[0] for s in spans})
    wall = max(s[2] for s in spans)
    print(f"{len(spans)} spans, {len(threads)} threads, {wall:.3f} s")
    print(f"{'phase':<20} {'wall s':>8} " + " ".join(f"{'thread ' + str(t):>9}" for t in threads))
    for top in TOP:
        for _, a, b, _, _ in [s for s in spans if s[3] == top and s[0] == 0]:
            busy = collections.Counter()
            for t, s, e, p, _ in spans:
                if p not in OUTER:
                    busy[t] += max(0.0, min(e, b) - max(s, a))
            cells = " ".join(f"{100 * busy[t] / max(b - a, 1e-9):8.0f}%" for t in threads)
            print(f"{top:<20} {b - a:8.3f} {cells}")
    total = collections.Counter()
    count = collections.Counter()
    for _, s, e, p, _ in spans:
        total[p] += e - s
        count[p] += 1
    print(f"\n{'span':<20} {'seconds':>8} {'count':>6}")
    for p, v in total.most_common():
        print(f"{p:<20} {v:8.3f} {count[p]:6d}")


if __name__ == "__main__":
    main(sys.argv[1])
