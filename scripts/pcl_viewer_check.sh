#!/usr/bin/env bash
# pcl_viewer check: segments the bundled simulated scan with smac_segment --color (the
# shipped model when there is one, else the scan's ground truth as semantics), reads the
# coloured PCD back with PCL (field check in tests/pcl/test_facade_tools.cpp), opens it in
# pcl_viewer under Xvfb (it must load every point and keep running), and saves a
# screenshot through PCL's visualiser (smac_screenshot) to docs/pcl_viewer_screenshot.png.
# Needs: pcl-tools, xvfb (scripts/setup.sh installs both).
#   bash scripts/pcl_viewer_check.sh [BUILD_DIR] [SCREENSHOT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shot=${2:-docs/pcl_viewer_screenshot.png}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

semantics=(--labels data/samples/sim_hdl64.label)
if ! ls data/models/*.smac > /dev/null 2>&1; then
  semantics+=(--oracle)
  echo "pcl_viewer_check: no shipped model yet; using the ground truth as semantics"
fi
"$build/tools/smac_segment" data/samples/sim_hdl64.bin "$tmp/scan.pcd" "${semantics[@]}" --color

points=$(python3 -c "import struct,sys; print(len(open('data/samples/sim_hdl64.bin','rb').read())//16)")
set +e
timeout 15 xvfb-run -a stdbuf -oL -eL pcl_viewer "$tmp/scan_color.pcd" > "$tmp/viewer.log" 2>&1
rc=$?
set -e
log=$(tr '\r' '\n' < "$tmp/viewer.log")
if [ "$rc" -ne 124 ]; then
  echo "pcl_viewer_check: pcl_viewer exited with $rc before the timeout:"; echo "$log"; exit 1
fi
if ! grep -q "${points} points" <<< "$log" || ! grep -q "rgba label" <<< "$log"; then
  echo "pcl_viewer_check: pcl_viewer did not load ${points} points with rgba and label:"; echo "$log"; exit 1
fi
echo "pcl_viewer: $(grep 'points\]' <<< "$log")  $(grep 'Available dimensions' <<< "$log")"

xvfb-run -a -s "-screen 0 1600x900x24" "$build/examples/smac_screenshot" "$tmp/scan_color.pcd" "$shot"
echo "pcl_viewer_check: ok"
