#include "pcl_smac/core/pipeline/class_prior_shift.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pcl_smac/core/error.h"

namespace pcl_smac {

namespace {

// softmax(logits / temperature), row by row, in double.
Eigen::MatrixXd posteriors(const ClassLogits& logits, double temperature) {
  if (logits.rows() == 0 || logits.cols() == 0) throw Error("class prior shift: no logits");
  if (!(temperature > 0)) throw Error("class prior shift: temperature " + std::to_string(temperature) + " is not positive");
  Eigen::MatrixXd p = logits.cast<double>() / temperature;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    auto row = p.row(i);
    row = (row.array() - row.maxCoeff()).exp().matrix();
    row /= row.sum();
  }
  return p;
}

void checkPriors(const std::vector<double>& priors, Eigen::Index classes, const char* what) {
  if (static_cast<Eigen::Index>(priors.size()) != classes)
    throw Error(std::string("class prior shift: ") + what + " has " + std::to_string(priors.size()) +
                " classes, the logits " + std::to_string(classes));
  double sum = 0;
  for (double v : priors) {
    if (!(v >= 0) || !std::isfinite(v)) throw Error(std::string("class prior shift: ") + what + " holds a negative or non-finite prior");
    sum += v;
  }
  if (!(sum > 0)) throw Error(std::string("class prior shift: ") + what + " sum to zero");
}

}  // namespace

std::vector<double> meanPosterior(const ClassLogits& logits, double temperature) {
  const Eigen::VectorXd mean = posteriors(logits, temperature).colwise().mean();
  return std::vector<double>(mean.data(), mean.data() + mean.size());
}

PriorShiftEstimate estimateTargetPriors(const ClassLogits& logits, const std::vector<double>& source_priors,
                                        double temperature, int max_iterations, double tolerance, double min_prior) {
  const Eigen::MatrixXd p = posteriors(logits, temperature);
  checkPriors(source_priors, p.cols(), "the source priors");
  const Eigen::Index C = p.cols();
  Eigen::VectorXd source(C), target(C);
  for (Eigen::Index c = 0; c < C; ++c) source[c] = source_priors[c];
  source /= source.sum();
  target = source;
  PriorShiftEstimate out;
  for (out.iterations = 0; out.iterations < max_iterations;) {
    Eigen::VectorXd weight(C);
    for (Eigen::Index c = 0; c < C; ++c) weight[c] = source[c] >= min_prior ? target[c] / source[c] : 1.0;
    Eigen::MatrixXd q = p * weight.asDiagonal();
    const Eigen::VectorXd norm = q.rowwise().sum();
    Eigen::VectorXd next = (q.array().colwise() / norm.array().max(1e-300)).colwise().mean().transpose();
    for (Eigen::Index c = 0; c < C; ++c)
      if (source[c] < min_prior) next[c] = source[c];  // not estimated
    next /= next.sum();
    const double step = (next - target).cwiseAbs().maxCoeff();
    target = next;
    ++out.iterations;
    if (step <= tolerance) {
      out.converged = true;
      break;
    }
  }
  out.priors.assign(target.data(), target.data() + C);
  return out;
}

std::vector<float> priorShiftLogitOffsets(const std::vector<double>& source_priors,
                                          const std::vector<double>& target_priors, double temperature,
                                          double min_prior) {
  if (source_priors.size() != target_priors.size())
    throw Error("class prior shift: " + std::to_string(source_priors.size()) + " source priors but " +
                std::to_string(target_priors.size()) + " target priors");
  std::vector<float> offsets(source_priors.size(), 0.0f);
  for (std::size_t c = 0; c < offsets.size(); ++c)
    if (source_priors[c] >= min_prior && target_priors[c] >= min_prior)
      offsets[c] = static_cast<float>(temperature * std::log(target_priors[c] / source_priors[c]));
  return offsets;
}

double fitTemperature(const ClassLogits& logits, const std::vector<int>& labels, double lo, double hi) {
  if (!(lo > 0) || !(hi > lo)) throw Error("temperature fit: bounds must satisfy 0 < lo < hi");
  if (static_cast<Eigen::Index>(labels.size()) != logits.rows())
    throw Error("temperature fit: " + std::to_string(labels.size()) + " labels for " +
                std::to_string(logits.rows()) + " rows of logits");
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < logits.rows(); ++i)
    if (labels[i] >= 0 && labels[i] < logits.cols()) rows.push_back(i);
  if (rows.empty()) throw Error("temperature fit: no labelled row");
  const auto nll = [&](double log_t) {
    const double inv = std::exp(-log_t);
    double sum = 0;
    for (Eigen::Index i : rows) {
      const auto row = logits.row(i).cast<double>() * inv;
      const double m = row.maxCoeff();
      sum += m + std::log((row.array() - m).exp().sum()) - row[labels[i]];
    }
    return sum / static_cast<double>(rows.size());
  };
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = std::log(lo), b = std::log(hi);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = nll(x1), f2 = nll(x2);
  while (b - a > 1e-4) {
    if (f1 <= f2) {
      b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = nll(x1);
    } else {
      a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = nll(x2);
    }
  }
  return std::exp((a + b) / 2);
}

}  // namespace pcl_smac
