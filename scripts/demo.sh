#!/usr/bin/env bash
# The main job on the bundled default: installs what is missing, builds, and segments the
# bundled simulated HDL-64E scan with the shipped model (data/models), writing a PointXYZL
# PCD, a coloured PointXYZRGBL PCD for pcl_viewer and a PNG render to ./demo_output, and
# printing the per-class counts, the time per stage and the PQ against the scan's labels.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
"$here/scripts/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target smac_segment >/dev/null
out="${DEMO_OUTPUT:-$PWD/demo_output}"
mkdir -p "$out"
"$build/tools/smac_segment" "$here/data/samples/sim_hdl64.bin" "$out/sample.pcd" --color \
  --labels "$here/data/samples/sim_hdl64.label"
