#!/usr/bin/python3
# Times sketch_sequence against the hand-written SQL that answers the same
# question, in one run on one database:
#
#   /usr/bin/python3 bench/search/time_sequences.py EXTENSION.so DB SKETCHES LABEL [REPEAT [EVERY]]
#
# SKETCHES holds drawings one per line (`posesketch-bench-search DB
# --dump-sketches FILE`); the sequences are every run of 2 and of 3
# consecutive drawings of it. For each length it prints one Markdown row:
# sketch_sequence p50 / p95 (default options: pose_limit 1000, max_gap_s 1),
# then the hand-written SQL (each drawing's sketch_search as a MATERIALIZED
# CTE, joined on clip_id and the gap between best frames, ranked by matched
# parts and mean score) with the same per-drawing limit, and with limit
# 100000 (every result, as one would write it to miss nothing), each with
# its ratio to sketch_sequence (that one takes seconds a sequence, so it runs
# once, unwarmed, on every EVERY-th sequence; EVERY 0 leaves it out); and
# the median number of sequences returned.
# Debian's python3 is needed: its sqlite3 module can load extensions.
import json
import sqlite3
import statistics
import sys
import time


def percentile(values, q):
    values = sorted(values)
    rank = max(1, -(-int(q * 1000) * len(values) // 1000))
    return values[min(rank, len(values)) - 1]


def hand_written_sql(n, limit):
    """The join a user writes by hand: one MATERIALIZED CTE per drawing."""
    ctes = ",\n".join(
        f"d{i} AS MATERIALIZED (SELECT clip_id, start_frame, end_frame, best_frame, score, matched_parts "
        f"FROM sketch_search(?{i + 1}, '{{\"limit\": {limit}}}'))"
        for i in range(n))
    joins = " ".join(f"JOIN d{i} USING (clip_id)" for i in range(1, n))
    gaps = " AND ".join(
        f"d{i}.best_frame > d{i - 1}.best_frame AND (d{i}.best_frame - d{i - 1}.best_frame) * c.frame_time <= 1.0"
        for i in range(1, n))
    frames = ", ".join(f"d{i}.best_frame" for i in range(n))
    score = " + ".join(f"d{i}.score" for i in range(n))
    parts = " + ".join(f"d{i}.matched_parts" for i in range(n))
    return (f"WITH {ctes}\n"
            f"SELECT d0.clip_id, d0.start_frame, d{n - 1}.end_frame, json_array({frames}) AS frames, "
            f"({score}) / {n}.0 AS score, {parts} AS matched_parts\n"
            f"FROM d0 {joins} JOIN clips AS c USING (clip_id)\n"
            f"WHERE {gaps}\n"
            f"ORDER BY matched_parts DESC, score LIMIT 100")


def timed(db, query, params, repeat, warm=True):
    for p in params if warm else params[:1]:  # warm: the index in memory, the pages cached
        db.execute(query, p).fetchall()
    times, counts = [], []
    for _ in range(repeat):
        for p in params:
            t = time.perf_counter()
            rows = db.execute(query, p).fetchall()
            times.append((time.perf_counter() - t) * 1000.0)
            counts.append(len(rows))
    return times, counts


def main():
    extension, database, sketches_file, label = sys.argv[1:5]
    repeat = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    every_nth = int(sys.argv[6]) if len(sys.argv) > 6 else 1
    sketches = [line.strip() for line in open(sketches_file) if line.strip()]
    db = sqlite3.connect(f"file:{database}?mode=ro", uri=True)
    db.enable_load_extension(True)
    db.load_extension(extension)
    frames = db.execute("SELECT sum(frame_count) FROM clips").fetchone()[0]
    for n in (2, 3):
        sequences = [sketches[i:i + n] for i in range(len(sketches) - n + 1)]
        ours, found = timed(db, "SELECT rank, clip_id, start_frame, end_frame, frames, score FROM sketch_sequence(?)",
                            [(json.dumps([json.loads(s) for s in seq]),) for seq in sequences], repeat)
        same, _ = timed(db, hand_written_sql(n, 1000), [tuple(seq) for seq in sequences], repeat)
        every = timed(db, hand_written_sql(n, 100000), [tuple(seq) for seq in sequences[::every_nth]], 1,
                      warm=False)[0] if every_nth else []
        p50, p95 = percentile(ours, 0.5), percentile(ours, 0.95)
        s50, s95 = percentile(same, 0.5), percentile(same, 0.95)
        e50, e95 = (percentile(every, 0.5), percentile(every, 0.95)) if every else (float("nan"), float("nan"))
        print(f"| {label} | {frames:,} | {n} | {len(sequences)} | {p50:.2f} / {p95:.2f} | "
              f"{s50:.2f} / {s95:.2f} | {s50 / p50:.2f}x | {e50:.1f} / {e95:.1f} ({len(every)}) | {e50 / p50:.1f}x | "
              f"{statistics.median(found):.0f} |", flush=True)


if __name__ == "__main__":
    main()
