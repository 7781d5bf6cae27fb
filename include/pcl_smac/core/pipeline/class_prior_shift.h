#pragma once
/// \file class_prior_shift.h
/// Label-shift adaptation (Saerens, Latinne and Decaestecker, "Adjusting the outputs of a
/// classifier to new a priori probabilities", 2002): the class priors of unlabelled target
/// data estimated by EM from a classifier's posteriors, and the logit offsets that move the
/// classifier from the source priors to the target ones. Temperature scaling (Guo et al.,
/// 2017) calibrates the posteriors first, as Alexandari et al. (2020) found EM needs.

#include <vector>

#include <Eigen/Core>

namespace pcl_smac {

/// Class logits, one row per sample (pixel), one column per class.
using ClassLogits = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The result of estimateTargetPriors.
struct PriorShiftEstimate {
  std::vector<double> priors;  ///< Target priors, summing to 1.
  int iterations = 0;
  bool converged = false;      ///< The last step moved no prior by more than the tolerance.
};

/// Mean of softmax(logits / temperature) over the rows: the priors a classifier implies on
/// that data. Throws pcl_smac::Error when `logits` has no row or `temperature` <= 0.
std::vector<double> meanPosterior(const ClassLogits& logits, double temperature = 1.0);

/// EM of Saerens et al. on the posteriors softmax(logits / temperature), starting from
/// `source_priors` (the mean posterior on the source data): each step re-weights every row
/// by target / source prior per class and takes the mean of the re-weighted posteriors as
/// the new target priors. Classes whose source prior is below `min_prior` keep weight 1
/// (their prior is not estimated). Throws pcl_smac::Error on an empty matrix, a prior
/// vector of another length, or priors that do not sum to a positive value.
PriorShiftEstimate estimateTargetPriors(const ClassLogits& logits, const std::vector<double>& source_priors,
                                        double temperature = 1.0, int max_iterations = 500,
                                        double tolerance = 1e-7, double min_prior = 1e-5);

/// Per-class logit offsets temperature * log(target / source): added to the classifier's
/// logits they multiply its (tempered) posteriors by target / source prior, so argmax
/// follows the target priors. Classes with a source or target prior below `min_prior` get 0.
/// Throws pcl_smac::Error when the lengths differ.
std::vector<float> priorShiftLogitOffsets(const std::vector<double>& source_priors,
                                          const std::vector<double>& target_priors,
                                          double temperature = 1.0, double min_prior = 1e-5);

/// The temperature T that minimises the mean negative log-likelihood of softmax(logits / T)
/// at the rows' labels (rows with a label < 0 or >= the class count are left out), by
/// golden-section search over log T in [lo, hi]. Throws pcl_smac::Error when no row is
/// labelled, the lengths differ, or the bounds are not 0 < lo < hi.
double fitTemperature(const ClassLogits& logits, const std::vector<int>& labels, double lo = 0.1, double hi = 10.0);

}  // namespace pcl_smac
