#!/bin/bash
# Cross-drive fine-tuning of the soup of f33 and f34a: ft33_c's script from another start.
# Usage: run.sh c|d|both CORE. Rule: data/runs/ftsoup_c/selection_rule.txt.
INIT=/work/runs/soup.smac PREFIX=ftsoup B=/work/runs/bin_ad exec /work/main/data/runs/ft33_c/run.sh "$@"
