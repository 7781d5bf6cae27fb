#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/io/formats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/eval/dense_index.h"

namespace pcl_smac {
namespace {

constexpr double kEps = 1e-15;  // the reference's guard against division by zero

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

// One point's classes and segment keys, as the accumulation loop sees them.
struct PointSegments {
  int pred_class, gt_class;
  std::uint64_t pred_key, gt_key;
};

// Raw SemanticKITTI labels: the segment key is the full 32-bit label (the reference's
// instance id), the class its learning_map entry.
struct RawSource {
  const std::uint32_t* pred;
  const std::uint32_t* gt;
  const std::int16_t* lut;
  const std::string* pred_name;
  const std::string* gt_name;
  const std::string* config_source;

  std::size_t runEnd(std::size_t i, std::size_t n) const {
    const std::uint32_t p = pred[i], g = gt[i];
    std::size_t j = i + 1;
    while (j < n && pred[j] == p && gt[j] == g) ++j;
    return j;
  }
  PointSegments get(std::size_t i) const {
    const int pc = lut[pred[i] & 0xFFFFu], gc = lut[gt[i] & 0xFFFFu];
    if (pc < 0) unknown(*pred_name, pred[i], i);
    if (gc < 0) unknown(*gt_name, gt[i], i);
    return {pc, gc, pred[i], gt[i]};
  }
  [[noreturn]] void unknown(const std::string& name, std::uint32_t label, std::size_t i) const {
    throw UnknownRawIdError(name + ": raw semantic id " + std::to_string(label & 0xFFFFu) + " (label " +
                            hex32(label) + " at point " + std::to_string(i) +
                            ") is not in the learning_map of " + *config_source);
  }
};

// Train ids and instance ids (the reference's addBatch inputs): segment = (class, instance).
struct TrainSource {
  const int* pred_class;
  const std::uint32_t* pred_inst;
  const int* gt_class;
  const std::uint32_t* gt_inst;

  std::size_t runEnd(std::size_t i, std::size_t n) const {
    std::size_t j = i + 1;
    while (j < n && pred_class[j] == pred_class[i] && gt_class[j] == gt_class[i] &&
           pred_inst[j] == pred_inst[i] && gt_inst[j] == gt_inst[i])
      ++j;
    return j;
  }
  PointSegments get(std::size_t i) const {
    return {pred_class[i], gt_class[i],
            (static_cast<std::uint64_t>(pred_class[i]) << 32) | pred_inst[i],
            (static_cast<std::uint64_t>(gt_class[i]) << 32) | gt_inst[i]};
  }
};

}  // namespace

namespace detail {

void ExactIouSum::add(double iou) {
  // iou in (0.5, 1]: iou * 2^53 is an integer <= 2^53, computed without rounding.
  const auto units = static_cast<std::uint64_t>(std::ldexp(iou, 53));
  lo += units;
  hi += lo < units;
}

void ExactIouSum::add(const ExactIouSum& o) {
  lo += o.lo;
  hi += o.hi + (lo < o.lo);
}

double ExactIouSum::value() const { return std::ldexp(static_cast<double>(hi), 11) + std::ldexp(static_cast<double>(lo), -53); }

}  // namespace detail

// Per-scan tables, reused from scan to scan.
struct PanopticEvaluator::Scratch {
  detail::DenseIndex pred_segments, gt_segments, pairs;
  std::vector<std::uint32_t> pred_area, gt_area, pair_count;
  std::vector<int> pred_class, gt_class;
  std::vector<char> pred_matched, gt_matched;
  std::vector<long long> conf, tp, fp, fn;
  std::vector<detail::ExactIouSum> iou_sum;

  void begin(int num_classes) {
    pred_segments.clear();
    gt_segments.clear();
    pairs.clear();
    pred_area.clear();
    gt_area.clear();
    pair_count.clear();
    pred_class.clear();
    gt_class.clear();
    const auto c = static_cast<std::size_t>(num_classes);
    conf.assign(c * c, 0);
    tp.assign(c, 0);
    fp.assign(c, 0);
    fn.assign(c, 0);
    iou_sum.assign(c, detail::ExactIouSum());
  }
};

PanopticEvaluator::PanopticEvaluator(const ClassConfig& config, PanopticEvaluatorOptions options)
    : options_(options), num_classes_(config.numClasses()), config_source_(config.source()), scratch_(std::make_unique<Scratch>()) {
  if (options_.min_points < 0) throw Error("PanopticEvaluator: min_points must be >= 0");
  if (num_classes_ > 32767) throw Error("PanopticEvaluator: too many classes in " + config.source());
  ignored_.resize(num_classes_);
  thing_.resize(num_classes_);
  names_.resize(num_classes_);
  for (int c = 0; c < num_classes_; ++c) {
    ignored_[c] = config.isIgnored(c);
    thing_[c] = config.isThing(c);
    names_[c] = config.trainName(c);
  }
  const std::int16_t unknown = options_.unknown_raw_ids == UnknownRawIds::MapToUnlabeled ? 0 : -1;
  raw_to_train_.assign(65536, unknown);
  for (const auto& [raw, train] : config.learningMap()) raw_to_train_[raw] = static_cast<std::int16_t>(train);
  reset();
}

PanopticEvaluator::~PanopticEvaluator() = default;
PanopticEvaluator::PanopticEvaluator(PanopticEvaluator&&) noexcept = default;
PanopticEvaluator& PanopticEvaluator::operator=(PanopticEvaluator&&) noexcept = default;

PanopticEvaluator::PanopticEvaluator(const PanopticEvaluator& o)
    : options_(o.options_), num_classes_(o.num_classes_), ignored_(o.ignored_), thing_(o.thing_),
      names_(o.names_), config_source_(o.config_source_), raw_to_train_(o.raw_to_train_), conf_(o.conf_), tp_(o.tp_), fp_(o.fp_), fn_(o.fn_),
      iou_sum_(o.iou_sum_), scans_(o.scans_), points_(o.points_), scratch_(std::make_unique<Scratch>()) {}

PanopticEvaluator& PanopticEvaluator::operator=(const PanopticEvaluator& o) {
  if (this != &o) {
    PanopticEvaluator copy(o);
    *this = std::move(copy);
  }
  return *this;
}

void PanopticEvaluator::reset() {
  const auto c = static_cast<std::size_t>(num_classes_);
  conf_.assign(c * c, 0);
  tp_.assign(c, 0);
  fp_.assign(c, 0);
  fn_.assign(c, 0);
  iou_sum_.assign(c, detail::ExactIouSum());
  scans_ = points_ = 0;
}

void PanopticEvaluator::addScan(const std::vector<std::uint32_t>& pred, const std::vector<std::uint32_t>& gt,
                                const std::string& pred_name, const std::string& gt_name) {
  if (pred.size() != gt.size())
    throw Error(pred_name + ": has " + std::to_string(pred.size()) + " labels but " + gt_name + " has " +
                std::to_string(gt.size()));
  addScan(pred.data(), gt.data(), pred.size(), pred_name, gt_name);
}

void PanopticEvaluator::addScan(const std::uint32_t* pred, const std::uint32_t* gt, std::size_t count,
                                const std::string& pred_name, const std::string& gt_name) {
  accumulate(RawSource{pred, gt, raw_to_train_.data(), &pred_name, &gt_name, &config_source_}, count);
}

void PanopticEvaluator::addScan(const LabelCloud& pred_cloud, const LabelCloud& gt_cloud,
                                const std::string& pred_name, const std::string& gt_name) {
  addScan(labelsOf(pred_cloud), labelsOf(gt_cloud), pred_name, gt_name);
}

void PanopticEvaluator::addTrainScan(const std::vector<int>& pred_class, const std::vector<std::uint32_t>& pred_inst,
                                     const std::vector<int>& gt_class, const std::vector<std::uint32_t>& gt_inst) {
  const std::size_t n = gt_class.size();
  if (pred_class.size() != n || pred_inst.size() != n || gt_inst.size() != n)
    throw Error("PanopticEvaluator::addTrainScan: input sizes differ (" + std::to_string(pred_class.size()) + ", " +
                std::to_string(pred_inst.size()) + ", " + std::to_string(n) + ", " + std::to_string(gt_inst.size()) +
                ")");
  for (std::size_t i = 0; i < n; ++i)
    if (pred_class[i] < 0 || pred_class[i] >= num_classes_ || gt_class[i] < 0 || gt_class[i] >= num_classes_)
      throw Error("PanopticEvaluator::addTrainScan: class id outside [0, " + std::to_string(num_classes_) +
                  ") at point " + std::to_string(i));
  accumulate(TrainSource{pred_class.data(), pred_inst.data(), gt_class.data(), gt_inst.data()}, n);
}

template <typename Source>
void PanopticEvaluator::accumulate(const Source& source, std::size_t n) {
  Scratch& s = *scratch_;
  s.begin(num_classes_);
  const std::size_t nc = static_cast<std::size_t>(num_classes_);

  // One pass over runs of identical (prediction, ground truth) labels: confusion matrix,
  // segment areas, and intersections of same-class segment pairs. Points whose ground
  // truth is ignored count in the confusion matrix only.
  for (std::size_t i = 0; i < n;) {
    const std::size_t j = source.runEnd(i, n);
    const auto run = static_cast<std::uint32_t>(j - i);
    const PointSegments p = source.get(i);
    i = j;
    s.conf[static_cast<std::size_t>(p.pred_class) * nc + static_cast<std::size_t>(p.gt_class)] += run;
    if (ignored_[p.gt_class]) continue;
    bool inserted = false;
    const std::uint32_t g = s.gt_segments.insert(p.gt_key, inserted);
    if (inserted) {
      s.gt_area.push_back(0);
      s.gt_class.push_back(p.gt_class);
    }
    s.gt_area[g] += run;
    if (ignored_[p.pred_class]) continue;
    const std::uint32_t q = s.pred_segments.insert(p.pred_key, inserted);
    if (inserted) {
      s.pred_area.push_back(0);
      s.pred_class.push_back(p.pred_class);
    }
    s.pred_area[q] += run;
    if (p.pred_class != p.gt_class) continue;
    const std::uint32_t k = s.pairs.insert((static_cast<std::uint64_t>(q) << 32) | g, inserted);
    if (inserted) s.pair_count.push_back(0);
    s.pair_count[k] += run;
  }

  // Matching: IoU > 0.5 (strict) makes a pair a true positive; such a pair is unique for
  // both of its segments, so no assignment problem arises.
  s.pred_matched.assign(s.pred_area.size(), 0);
  s.gt_matched.assign(s.gt_area.size(), 0);
  for (std::uint32_t k = 0; k < s.pair_count.size(); ++k) {
    const std::uint64_t key = s.pairs.key(k);
    const auto q = static_cast<std::uint32_t>(key >> 32), g = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    const double inter = s.pair_count[k];
    const double uni = static_cast<double>(s.pred_area[q]) + static_cast<double>(s.gt_area[g]) - inter;
    const double iou = inter / uni;
    if (iou > 0.5) {
      const int c = s.gt_class[g];
      ++s.tp[c];
      s.iou_sum[c].add(iou);
      s.pred_matched[q] = 1;
      s.gt_matched[g] = 1;
    }
  }
  const auto min_points = static_cast<std::uint32_t>(options_.min_points);
  for (std::size_t g = 0; g < s.gt_area.size(); ++g)
    if (!s.gt_matched[g] && s.gt_area[g] >= min_points) ++s.fn[s.gt_class[g]];
  for (std::size_t q = 0; q < s.pred_area.size(); ++q)
    if (!s.pred_matched[q] && s.pred_area[q] >= min_points) ++s.fp[s.pred_class[q]];

  // Commit (only now, so a scan that threw above leaves the totals untouched).
  for (std::size_t e = 0; e < conf_.size(); ++e) conf_[e] += s.conf[e];
  for (std::size_t c = 0; c < nc; ++c) {
    tp_[c] += s.tp[c];
    fp_[c] += s.fp[c];
    fn_[c] += s.fn[c];
    iou_sum_[c].add(s.iou_sum[c]);
  }
  ++scans_;
  points_ += static_cast<long long>(n);
}

void PanopticEvaluator::merge(const PanopticEvaluator& other) {
  if (other.num_classes_ != num_classes_ || other.ignored_ != ignored_ ||
      other.options_.min_points != options_.min_points)
    throw Error("PanopticEvaluator::merge: evaluators differ in classes or min_points");
  for (std::size_t e = 0; e < conf_.size(); ++e) conf_[e] += other.conf_[e];
  for (int c = 0; c < num_classes_; ++c) {
    tp_[c] += other.tp_[c];
    fp_[c] += other.fp_[c];
    fn_[c] += other.fn_[c];
    iou_sum_[c].add(other.iou_sum_[c]);
  }
  scans_ += other.scans_;
  points_ += other.points_;
}

PanopticResults PanopticEvaluator::results() const {
  PanopticResults r;
  r.scans = scans_;
  r.points = points_;
  r.min_points = options_.min_points;
  const auto nc = static_cast<std::size_t>(num_classes_);
  std::vector<double> pq, sq, rq, iou, pq_th, sq_th, rq_th, iou_th, pq_st, sq_st, rq_st, iou_st, dagger;
  for (int c = 0; c < num_classes_; ++c) {
    if (ignored_[c]) continue;
    ClassScores s;
    s.train_id = c;
    s.name = names_[c];
    s.is_thing = thing_[c] != 0;
    s.tp = tp_[c];
    s.fp = fp_[c];
    s.fn = fn_[c];
    s.iou_sum = iou_sum_[c].value();
    const double tp = static_cast<double>(tp_[c]);
    s.sq = s.iou_sum / std::max(tp, kEps);
    s.rq = tp / std::max(tp + 0.5 * static_cast<double>(fp_[c]) + 0.5 * static_cast<double>(fn_[c]), kEps);
    s.pq = s.sq * s.rq;
    // Semantic IoU from conf[pred][gt] with the columns of ignored ground truth zeroed.
    long long row = 0, col = 0;
    for (std::size_t g = 0; g < nc; ++g)
      if (!ignored_[g]) row += conf_[static_cast<std::size_t>(c) * nc + g];
    for (std::size_t p = 0; p < nc; ++p) col += conf_[p * nc + static_cast<std::size_t>(c)];
    s.sem_tp = conf_[static_cast<std::size_t>(c) * nc + static_cast<std::size_t>(c)];
    s.sem_fp = row - s.sem_tp;
    s.sem_fn = col - s.sem_tp;
    s.iou = static_cast<double>(s.sem_tp) / std::max(static_cast<double>(s.sem_tp + s.sem_fp + s.sem_fn), kEps);

    pq.push_back(s.pq);
    sq.push_back(s.sq);
    rq.push_back(s.rq);
    iou.push_back(s.iou);
    if (s.is_thing) {
      pq_th.push_back(s.pq);
      sq_th.push_back(s.sq);
      rq_th.push_back(s.rq);
      iou_th.push_back(s.iou);
    } else {
      pq_st.push_back(s.pq);
      sq_st.push_back(s.sq);
      rq_st.push_back(s.rq);
      iou_st.push_back(s.iou);
    }
    r.classes.push_back(std::move(s));
  }
  dagger = pq_th;
  dagger.insert(dagger.end(), iou_st.begin(), iou_st.end());
  r.pq = mean(pq);
  r.sq = mean(sq);
  r.rq = mean(rq);
  r.miou = mean(iou);
  r.pq_dagger = mean(dagger);
  r.pq_things = mean(pq_th);
  r.sq_things = mean(sq_th);
  r.rq_things = mean(rq_th);
  r.miou_things = mean(iou_th);
  r.pq_stuff = mean(pq_st);
  r.sq_stuff = mean(sq_st);
  r.rq_stuff = mean(rq_st);
  r.miou_stuff = mean(iou_st);
  return r;
}

const ClassScores& PanopticResults::byTrainId(int train_id) const {
  for (const auto& c : classes)
    if (c.train_id == train_id) return c;
  throw Error("no scores for train id " + std::to_string(train_id) + " (ignored or unknown)");
}

const ClassScores& PanopticResults::byName(const std::string& name) const {
  for (const auto& c : classes)
    if (c.name == name) return c;
  throw Error("no scores for a class named '" + name + "'");
}

PanopticResults evaluateLabelFiles(const std::string& gt_path, const std::string& pred_path,
                                   const ClassConfig& config, PanopticEvaluatorOptions options) {
  const std::vector<std::uint32_t> gt = readLabels(gt_path);
  const std::vector<std::uint32_t> pred = readLabels(pred_path);
  PanopticEvaluator evaluator(config, options);
  evaluator.addScan(pred, gt, pred_path, gt_path);
  return evaluator.results();
}

}  // namespace pcl_smac
