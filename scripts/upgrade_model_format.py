#!/usr/bin/env python3
"""Converts a pcl_smac model file of format 1 to format 2 (adds weights_crc32).

Format 2 (include/pcl_smac/net/model_io.h) stores the CRC-32 of the LibTorch weights
archive in the header; the weights themselves are unchanged, so the converted model gives
bit-identical results. The output is written to a temporary name and renamed; the input
is never modified.

Usage: scripts/upgrade_model_format.py IN.smac OUT.smac
"""
import os
import sys
import tempfile
import zlib


def fail(message):
    print(f"upgrade_model_format: error: {message}", file=sys.stderr)
    sys.exit(1)


def upgrade(data, source):
    lines = []
    pos = 0
    while True:
        eol = data.find(b"\n", pos)
        if eol < 0:
            fail(f"{source}: truncated model file (header not terminated)")
        line = data[pos:eol]
        pos = eol + 1
        if line == b"end":
            break
        lines.append(line)
    if not lines or lines[0] != b"pcl_smac-model 1":
        fail(f"{source}: not a pcl_smac model file of format 1 (first line {lines[0][:40]!r})"
             if lines else f"{source}: empty header")
    fields = dict(l.split(b" ", 1) for l in lines[1:] if b" " in l)
    if b"weights_crc32" in fields:
        fail(f"{source}: already has weights_crc32")
    try:
        size = int(fields[b"weights_bytes"])
    except (KeyError, ValueError):
        fail(f"{source}: model header has no valid weights_bytes")
    weights = data[pos:]
    if size <= 0 or len(weights) < size:
        fail(f"{source}: truncated model file ({len(weights)} of {size} weight bytes)")
    out = [b"pcl_smac-model 2"]
    for line in lines[1:]:
        out.append(line)
        if line.startswith(b"weights_bytes "):
            out.append(b"weights_crc32 %d" % zlib.crc32(weights[:size]))
    return b"\n".join(out) + b"\nend\n" + weights


def main():
    if len(sys.argv) != 3 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    src, dst = sys.argv[1], sys.argv[2]
    if os.path.exists(dst) and os.path.samefile(src, dst):
        fail(f"{dst}: output would overwrite the input; choose another path")
    try:
        with open(src, "rb") as f:
            data = f.read()
    except OSError as e:
        fail(f"{src}: cannot open model file: {e.strerror}")
    result = upgrade(data, src)
    directory = os.path.dirname(os.path.abspath(dst))
    try:
        fd, tmp = tempfile.mkstemp(prefix=os.path.basename(dst) + ".", suffix=".tmp", dir=directory)
    except OSError as e:
        fail(f"{dst}: cannot create output file: {e.strerror}")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(result)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, dst)
    except OSError as e:
        os.unlink(tmp)
        fail(f"{dst}: write failed: {e.strerror}")


if __name__ == "__main__":
    main()
