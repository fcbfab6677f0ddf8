#!/usr/bin/python3
# Times sketch_search of any build of posesketch.so (for instance an older
# commit's, to compare against) over drawings written by
# `posesketch-bench-search DB --dump-sketches FILE`, one per line:
#
#   /usr/bin/python3 bench/search/time_extension.py EXTENSION.so DB SKETCHES [REPEAT]
#
# Prints p50 / p95 / p99 in milliseconds of the default search, selecting the
# columns that need no frame vectors, after one warm-up pass. Debian's python3
# is needed: it is the one whose sqlite3 module can load extensions.
import sqlite3
import sys
import time


def percentile(values, q):
    values = sorted(values)
    rank = max(1, -(-int(q * 1000) * len(values) // 1000))
    return values[min(rank, len(values)) - 1]


def main():
    extension, database, sketches_file = sys.argv[1:4]
    repeat = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    sketches = [line.strip() for line in open(sketches_file) if line.strip()]
    db = sqlite3.connect(f"file:{database}?mode=ro", uri=True)
    db.enable_load_extension(True)
    db.load_extension(extension)
    query = "SELECT rank, clip_id, start_frame, end_frame, parts, frequency FROM sketch_search(?)"
    for s in sketches:
        db.execute(query, (s,)).fetchall()
    times = []
    for _ in range(repeat):
        for s in sketches:
            t = time.perf_counter()
            db.execute(query, (s,)).fetchall()
            times.append((time.perf_counter() - t) * 1000.0)
    print(f"{percentile(times, 0.5):.3f} / {percentile(times, 0.95):.3f} / {percentile(times, 0.99):.3f}")


if __name__ == "__main__":
    main()
