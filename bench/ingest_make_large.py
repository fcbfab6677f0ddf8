#!/usr/bin/env python3
"""Makes a large BVH for bench/ingest.sh: the source clip's HIERARCHY, then its
frames repeated until the file reaches at least MIN_BYTES, with the Frames:
header set to the rows actually written. Line endings follow the source's.

usage: ingest_make_large.py SOURCE.bvh OUTPUT.bvh MIN_BYTES
"""
import os
import re
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.strip())
    source, output, min_bytes = sys.argv[1], sys.argv[2], int(sys.argv[3])
    data = open(source, "rb").read()
    newline = b"\r\n" if b"\r\n" in data else b"\n"
    match = re.search(rb"Frames:\s*(\d+)\s*(\r?\n)\s*Frame Time:[^\r\n]*\r?\n", data)
    if not match:
        sys.exit(f"{source}: no 'Frames:' / 'Frame Time:' lines")
    header_before, header_time = data[: match.start()], match.group(0)[match.group(0).index(b"Frame Time"):]
    rows = [r for r in data[match.end():].split(newline) if r.strip()]
    if not rows:
        sys.exit(f"{source}: no frame rows")
    body = newline.join(rows) + newline
    def header(frames):
        return header_before + b"Frames: " + str(frames).encode() + newline + header_time

    copies = max(1, -(-(min_bytes - len(header(0)) - 8) // len(body)))
    frames = copies * len(rows)
    tmp = output + ".partial"
    with open(tmp, "wb") as out:
        out.write(header(frames))
        for _ in range(copies):
            out.write(body)
    os.replace(tmp, output)
    print(f"{output}: {frames} frames ({copies} copies of {len(rows)}), {os.path.getsize(output)} bytes")


if __name__ == "__main__":
    main()
