#pragma once
// A plain, slow transcription of the SemanticKITTI reference evaluator (semantic-kitti-api
// auxiliary/eval_np.py `PanopticEval` plus the aggregation of evaluate_panoptic.py), step
// by step as EVALUATION.md section 3 describes it: class LUT of size max_key + 100 filled
// with 0, instance id = full label + 1, one masked pass over all points per class,
// std::map for every np.unique, pairs keyed and sorted as (gt, pred) like the offset
// combos, things and stuff taken from the script's hard-coded name lists.
// It shares no code with pcl_smac::PanopticEvaluator and serves as the tests' oracle
// (and as the benchmark's in-process baseline).
#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pcl_smac/core/class_config.h"

namespace pcl_smac_test {

struct ReferenceScores {
  std::map<std::string, double> pq, sq, rq, iou;  // by class name
  double pq_mean = 0, pq_dagger = 0, sq_mean = 0, rq_mean = 0, iou_mean = 0;
  double pq_stuff = 0, rq_stuff = 0, sq_stuff = 0, pq_things = 0, rq_things = 0, sq_things = 0;
  std::map<std::string, long long> tp, fp, fn;
};

class ReferencePanopticEval {
 public:
  ReferencePanopticEval(const pcl_smac::ClassConfig& config, long long min_points)
      : config_(config), min_points_(min_points) {
    n_classes_ = static_cast<int>(config.learningMapInv().size());
    int max_key = 0;
    for (const auto& kv : config.learningMap()) max_key = std::max(max_key, static_cast<int>(kv.first));
    lut_.assign(static_cast<std::size_t>(max_key) + 100, 0);
    for (const auto& kv : config.learningMap()) lut_[kv.first] = kv.second;
    for (int c = 0; c < n_classes_; ++c) {
      if (config.isIgnored(c))
        ignore_.push_back(c);
      else
        include_.push_back(c);
    }
    conf_.assign(n_classes_, std::vector<long long>(n_classes_, 0));
    tp_.assign(n_classes_, 0);
    fp_.assign(n_classes_, 0);
    fn_.assign(n_classes_, 0);
    iou_.assign(n_classes_, 0.0);
  }

  // evaluate_panoptic.py: sem = class_lut[label & 0xFFFF], inst = label.
  void addLabels(const std::vector<std::uint32_t>& pred, const std::vector<std::uint32_t>& gt) {
    std::vector<long long> x_sem, x_inst, y_sem, y_inst;
    for (std::size_t i = 0; i < pred.size(); ++i) {
      x_sem.push_back(lut_.at(pred[i] & 0xFFFFu));
      x_inst.push_back(pred[i]);
      y_sem.push_back(lut_.at(gt[i] & 0xFFFFu));
      y_inst.push_back(gt[i]);
    }
    addBatch(x_sem, x_inst, y_sem, y_inst);
  }

  void addBatch(const std::vector<long long>& x_sem, std::vector<long long> x_inst, std::vector<long long> y_sem_in,
                std::vector<long long> y_inst) {
    // addBatchSemIoU
    for (std::size_t i = 0; i < x_sem.size(); ++i) conf_[x_sem[i]][y_sem_in[i]] += 1;
    // addBatchPanoptic
    for (auto& v : x_inst) v += 1;
    for (auto& v : y_inst) v += 1;
    std::vector<long long> xs = x_sem, ys = y_sem_in;
    for (int cl : ignore_) {
      std::vector<long long> xs2, ys2, xi2, yi2;
      for (std::size_t i = 0; i < ys.size(); ++i)
        if (ys[i] != cl) {
          xs2.push_back(xs[i]);
          ys2.push_back(ys[i]);
          xi2.push_back(x_inst[i]);
          yi2.push_back(y_inst[i]);
        }
      xs = xs2;
      ys = ys2;
      x_inst = xi2;
      y_inst = yi2;
    }
    for (int cl : include_) {
      std::vector<long long> x_in(xs.size()), y_in(ys.size());
      for (std::size_t i = 0; i < xs.size(); ++i) {
        x_in[i] = x_inst[i] * (xs[i] == cl ? 1 : 0);
        y_in[i] = y_inst[i] * (ys[i] == cl ? 1 : 0);
      }
      std::map<long long, long long> counts_pred, counts_gt;
      std::map<std::pair<long long, long long>, long long> counts_combo;  // (gt, pred)
      for (std::size_t i = 0; i < x_in.size(); ++i) {
        if (x_in[i] > 0) counts_pred[x_in[i]] += 1;
        if (y_in[i] > 0) counts_gt[y_in[i]] += 1;
        if (x_in[i] > 0 && y_in[i] > 0) counts_combo[{y_in[i], x_in[i]}] += 1;
      }
      std::set<long long> matched_pred, matched_gt;
      long long tp = 0;
      double iou_sum = 0.0;
      for (const auto& [combo, inter] : counts_combo) {
        const long long gt_area = counts_gt.at(combo.first), pred_area = counts_pred.at(combo.second);
        const long long uni = gt_area + pred_area - inter;
        const double iou = static_cast<double>(inter) / static_cast<double>(uni);
        if (iou > 0.5) {
          ++tp;
          iou_sum += iou;
          matched_gt.insert(combo.first);
          matched_pred.insert(combo.second);
        }
      }
      tp_[cl] += tp;
      iou_[cl] += iou_sum;
      for (const auto& [id, area] : counts_gt)
        if (area >= min_points_ && !matched_gt.count(id)) fn_[cl] += 1;
      for (const auto& [id, area] : counts_pred)
        if (area >= min_points_ && !matched_pred.count(id)) fp_[cl] += 1;
    }
  }

  ReferenceScores scores() const {
    const double eps = 1e-15;
    std::vector<double> sq_all(n_classes_), rq_all(n_classes_), pq_all(n_classes_), iou_all(n_classes_);
    for (int c = 0; c < n_classes_; ++c) {
      sq_all[c] = iou_[c] / std::max(static_cast<double>(tp_[c]), eps);
      rq_all[c] = static_cast<double>(tp_[c]) /
                  std::max(tp_[c] + 0.5 * static_cast<double>(fp_[c]) + 0.5 * static_cast<double>(fn_[c]), eps);
      pq_all[c] = sq_all[c] * rq_all[c];
    }
    // getSemIoU: zero the ignored columns, then tp = diag, fp = row sum - tp, fn = col sum - tp.
    std::vector<std::vector<double>> conf(n_classes_, std::vector<double>(n_classes_));
    for (int p = 0; p < n_classes_; ++p)
      for (int g = 0; g < n_classes_; ++g) conf[p][g] = static_cast<double>(conf_[p][g]);
    for (int p = 0; p < n_classes_; ++p)
      for (int g : ignore_) conf[p][g] = 0;
    double iou_mean = 0;
    for (int c = 0; c < n_classes_; ++c) {
      double row = 0, col = 0;
      for (int k = 0; k < n_classes_; ++k) {
        row += conf[c][k];
        col += conf[k][c];
      }
      const double tp = conf[c][c], fp = row - tp, fn = col - tp;
      iou_all[c] = tp / std::max(tp + fp + fn, eps);
    }
    for (int c : include_) iou_mean += iou_all[c];
    iou_mean /= static_cast<double>(include_.size());

    ReferenceScores s;
    for (int c = 0; c < n_classes_; ++c) {
      const std::string name = config_.labels().at(config_.learningMapInv().at(c));
      s.pq[name] = pq_all[c];
      s.sq[name] = sq_all[c];
      s.rq[name] = rq_all[c];
      s.iou[name] = iou_all[c];
      s.tp[name] = tp_[c];
      s.fp[name] = fp_[c];
      s.fn[name] = fn_[c];
    }
    const std::vector<std::string> things = {"car",    "truck",     "bicycle",     "motorcycle",
                                             "other-vehicle", "person", "bicyclist", "motorcyclist"};
    const std::vector<std::string> stuff = {"road",  "sidewalk", "parking", "other-ground", "building", "vegetation",
                                            "trunk", "terrain",  "fence",   "pole",         "traffic-sign"};
    auto meanOf = [](const std::map<std::string, double>& m, const std::vector<std::string>& names) {
      double sum = 0;
      for (const auto& n : names) sum += m.at(n);
      return sum / static_cast<double>(names.size());
    };
    std::vector<std::string> all = things;
    all.insert(all.end(), stuff.begin(), stuff.end());
    s.pq_mean = meanOf(s.pq, all);
    s.rq_mean = meanOf(s.rq, all);
    s.sq_mean = meanOf(s.sq, all);
    double dagger = 0;
    for (const auto& n : things) dagger += s.pq.at(n);
    for (const auto& n : stuff) dagger += s.iou.at(n);
    s.pq_dagger = dagger / static_cast<double>(all.size());
    s.pq_things = meanOf(s.pq, things);
    s.rq_things = meanOf(s.rq, things);
    s.sq_things = meanOf(s.sq, things);
    s.pq_stuff = meanOf(s.pq, stuff);
    s.rq_stuff = meanOf(s.rq, stuff);
    s.sq_stuff = meanOf(s.sq, stuff);
    s.iou_mean = iou_mean;
    return s;
  }

 private:
  const pcl_smac::ClassConfig& config_;
  long long min_points_;
  int n_classes_ = 0;
  std::vector<int> lut_, ignore_, include_;
  std::vector<std::vector<long long>> conf_;
  std::vector<long long> tp_, fp_, fn_;
  std::vector<double> iou_;
};

}  // namespace pcl_smac_test
