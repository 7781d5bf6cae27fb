#!/usr/bin/env python3
"""Converts a pcl_smac model file of format 1 to format 2 (adds weights_crc32).

A training checkpoint (`checkpoint.ckpt`, first line `pcl_smac-checkpoint 1`) embeds a model
file; its embedded model is converted the same way and `model_bytes` updated, so that
`smac_train --resume` of today can continue a run started before format 2. The optimizer
state is copied unchanged.

Format 2 (include/pcl_smac/net/model_io.h) stores the CRC-32 of the LibTorch weights
archive in the header; the weights themselves are unchanged, so the converted model gives
bit-identical results. The output is written to a temporary name and renamed; the input
is never modified.

Usage: scripts/upgrade_model_format.py IN.smac|IN.ckpt OUT
"""
import os
import sys
import tempfile
import zlib


def fail(message):
    print(f"upgrade_model_format: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_header(data, source, what):
    """Returns (header lines without the final 'end', offset of the payload)."""
    lines = []
    pos = 0
    while True:
        eol = data.find(b"\n", pos)
        if eol < 0:
            fail(f"{source}: truncated {what} (header not terminated)")
        line = data[pos:eol]
        pos = eol + 1
        if line == b"end":
            return lines, pos
        lines.append(line)


def upgrade(data, source):
    lines, pos = read_header(data, source, "model file")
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


def upgrade_checkpoint(data, source):
    lines, pos = read_header(data, source, "checkpoint")
    fields = dict(l.split(b" ", 1) for l in lines[1:] if b" " in l)
    try:
        model_bytes = int(fields[b"model_bytes"])
        optim_bytes = int(fields[b"optim_bytes"])
    except (KeyError, ValueError):
        fail(f"{source}: checkpoint header has no valid model_bytes / optim_bytes")
    if model_bytes <= 0 or optim_bytes < 0 or len(data) < pos + model_bytes + optim_bytes:
        fail(f"{source}: truncated checkpoint ({len(data) - pos} of {model_bytes + optim_bytes} payload bytes)")
    model = upgrade(data[pos:pos + model_bytes], source + " (embedded model)")
    out = [b"model_bytes %d" % len(model) if l.startswith(b"model_bytes ") else l for l in lines]
    return b"\n".join(out) + b"\nend\n" + model + data[pos + model_bytes:pos + model_bytes + optim_bytes]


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
    result = upgrade_checkpoint(data, src) if data.startswith(b"pcl_smac-checkpoint 1\n") else upgrade(data, src)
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
