#pragma once
/// \file panoptic_report.h
/// Text forms of PanopticResults: the reference's `scores.txt`, a JSON file with every
/// figure, and the two tables smac_evaluate prints (the paper's Table I and a per-class
/// table). Kept apart from the evaluator, which only accumulates.

#include <string>

#include "pcl_smac/core/eval/panoptic_evaluator.h"

namespace pcl_smac {

/// A double as Python's repr() writes it, lower-cased as PyYAML dumps floats: the
/// shortest digits that read back to the same value, fixed notation for exponents -5 <
/// e < 16, else "d.ddde-05" (PyYAML inserts ".0" into "1e-05").
std::string pyyamlFloat(double value);

/// The reference's `scores.txt`: YAML with pq_mean, pq_dagger, sq_mean, rq_mean, iou_mean,
/// pq/rq/sq of stuff and things (fractions), keys sorted as PyYAML's dump writes them.
std::string scoresYaml(const PanopticResults& results);

/// Every figure as JSON: the means under the reference's key names plus mIoU of things and
/// stuff, the counts of scans and points, min_points, and per class its name, kind, PQ, SQ,
/// RQ, IoU, TP/FP/FN, IoU sum and semantic point counts.
std::string resultsJson(const PanopticResults& results);

/// One header line and one row in percent, with the columns of the paper's Table I:
/// PQ, PQ-dagger, RQ, SQ, PQ/RQ/SQ of things, PQ/RQ/SQ of stuff, mIoU.
std::string formatSummaryTable(const PanopticResults& results);

/// One row per class: name, thing/stuff, PQ, SQ, RQ, IoU (percent), TP, FP, FN.
std::string formatClassTable(const PanopticResults& results);

}  // namespace pcl_smac
