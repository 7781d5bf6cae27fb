// smac_evaluate: panoptic (PQ, SQ, RQ, PQ-dagger) and semantic (mIoU) scores of
// SemanticKITTI-layout predictions, with the figures of the reference evaluate_panoptic.py.
// Pairs files by name, reads and evaluates them on every core, prints the paper's Table I
// and a per-class table, and with --output writes scores.txt (the reference's keys) and
// scores.json (everything).
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <boost/program_options.hpp>

#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/atomic_file.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/class_config.h"
#include "pcl_smac/core/eval/panoptic_evaluator.h"
#include "pcl_smac/core/eval/panoptic_report.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace pcl_smac;

namespace {

constexpr const char* kUnknownHint = "; pass --map-unknown-to-unlabeled to evaluate such points as unlabeled";

struct ScanPair {
  std::string gt, pred;
};

std::string listNames(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(names.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > shown) out += ", ... and " + std::to_string(names.size() - shown) + " more";
  return out;
}

// Ground-truth and prediction files of the sequences, paired by name. Every missing or
// extra prediction is an error that names the files.
std::vector<ScanPair> pairFiles(const std::string& dataset, const std::string& predictions,
                                const std::vector<int>& sequences) {
  SemanticKittiDataset ds(dataset);  // checks <dataset>/sequences
  if (!fs::is_directory(fs::path(predictions) / "sequences"))
    throw fileError(predictions, "no 'sequences' directory (expected <predictions>/sequences/NN/predictions/*.label)");
  std::vector<ScanPair> pairs;
  std::vector<std::string> missing, extra;
  for (int seq : sequences) {
    const std::string gt_dir = (fs::path(dataset) / "sequences" / sequenceName(seq) / "labels").string();
    const std::string pred_dir = (fs::path(predictions) / "sequences" / sequenceName(seq) / "predictions").string();
    if (!fs::is_directory(gt_dir))
      throw fileError(gt_dir, "missing: no ground-truth labels for sequence " + sequenceName(seq) +
                                  " (SemanticKITTI publishes none for its test split)");
    if (!fs::is_directory(pred_dir))
      throw fileError(pred_dir, "missing: no predictions for sequence " + sequenceName(seq));
    const std::vector<std::string> gt_names = listStems(gt_dir, ".label");
    const std::vector<std::string> pred_names = listStems(pred_dir, ".label");
    if (gt_names.empty()) throw fileError(gt_dir, "holds no .label files");
    const std::set<std::string> gt_set(gt_names.begin(), gt_names.end()), pred_set(pred_names.begin(), pred_names.end());
    for (const auto& name : gt_names) {
      const std::string pred = (fs::path(pred_dir) / (name + ".label")).string();
      if (!pred_set.count(name))
        missing.push_back(pred);
      else
        pairs.push_back({(fs::path(gt_dir) / (name + ".label")).string(), pred});
    }
    for (const auto& name : pred_names)
      if (!gt_set.count(name)) extra.push_back((fs::path(pred_dir) / (name + ".label")).string());
  }
  if (!missing.empty() || !extra.empty()) {
    std::string msg = "predictions do not pair with the ground truth by name:";
    if (!missing.empty())
      msg += " " + std::to_string(missing.size()) + " missing prediction file(s): " + listNames(missing) + ".";
    if (!extra.empty())
      msg += " " + std::to_string(extra.size()) + " extra prediction file(s) without ground truth: " +
             listNames(extra) + ".";
    throw Error(msg);
  }
  return pairs;
}

// Label buffers of one worker, reused from scan to scan.
struct LabelBuffers {
  std::vector<std::uint32_t> gt, pred;
};

void addPair(PanopticEvaluator& evaluator, const ScanPair& pair, LabelBuffers& buffers) {
  std::vector<std::uint32_t>& gt = buffers.gt;
  std::vector<std::uint32_t>& pred = buffers.pred;
  readLabels(pair.gt, gt);
  readLabels(pair.pred, pred);
  if (pred.size() != gt.size())
    throw fileError(pair.pred, "has " + std::to_string(pred.size()) + " labels but its ground truth " + pair.gt +
                                   " has " + std::to_string(gt.size()));
  try {
    evaluator.addScan(pred, gt, pair.pred, pair.gt);
  } catch (const UnknownRawIdError& e) {
    throw Error(std::string(e.what()) + kUnknownHint);
  }
}

// Evaluates the pairs on `threads` threads, each with its own evaluator over a contiguous
// share of the list; merged in thread order, so a given thread count gives the same
// figures on every run.
PanopticEvaluator evaluateAll(const std::vector<ScanPair>& pairs, const ClassConfig& config,
                              const PanopticEvaluatorOptions& options, unsigned threads) {
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(pairs.size())));
  std::vector<PanopticEvaluator> partial(threads, PanopticEvaluator(config, options));
  tools::ProgressBar bar("evaluate", pairs.size(), "scans");
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto work = [&](unsigned t) {
    const std::size_t begin = pairs.size() * t / threads, end = pairs.size() * (t + 1) / threads;
    LabelBuffers buffers;
    for (std::size_t i = begin; i < end && !failed; ++i) {
      try {
        addPair(partial[t], pairs[i], buffers);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      bar.advance();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  if (first_error) std::rethrow_exception(first_error);
  bar.finish();
  PanopticEvaluator total(config, options);
  for (const auto& p : partial) total.merge(p);
  return total;
}

void writeOutputs(const std::string& dir, const PanopticResults& results) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw fileError(dir, "cannot create output directory" + (ec ? ": " + ec.message() : ""));
  const std::string yaml = scoresYaml(results), json = resultsJson(results);
  const std::string scores = (fs::path(dir) / "scores.txt").string(), all = (fs::path(dir) / "scores.json").string();
  writeFileAtomic(scores, yaml.data(), yaml.size());
  try {
    writeFileAtomic(all, json.data(), json.size());
  } catch (...) {
    // The two files are one result: none rather than half of it (e.g. on a full disk).
    std::remove(scores.c_str());
    throw;
  }
  std::printf("wrote %s and %s\n", scores.c_str(), all.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_evaluate", [&]() {
    std::string dataset, predictions, split, sequences_text, config_path, output, gt_file, pred_file;
    int min_points = 50;
    unsigned threads = 0;
    po::options_description opts(
        "Usage: smac_evaluate --dataset D --predictions P [--split valid|train|test | --sequences 00,08] [options]\n"
        "       smac_evaluate --gt FILE.label --pred FILE.label [options]\n"
        "Panoptic (PQ, SQ, RQ, PQ-dagger) and semantic (mIoU) scores as the SemanticKITTI reference computes them",
        110, 55);
    opts.add_options()("help,h", "show this help")
        ("dataset,d", po::value(&dataset), "SemanticKITTI root with sequences/NN/labels/*.label")
        ("predictions,p", po::value(&predictions), "root with sequences/NN/predictions/*.label (raw ids)")
        ("split,s", po::value(&split), "split of the class config: train, valid or test (default valid)")
        ("sequences", po::value(&sequences_text), "sequences instead of a split, e.g. 00,08 or 0-7,9")
        ("config", po::value(&config_path), "class YAML (default: the bundled semantic-kitti.yaml)")
        ("min-inst-points", po::value(&min_points)->default_value(50),
         "unmatched segments smaller than this are not FP/FN (nuScenes: 15)")
        ("output", po::value(&output), "directory for scores.txt and scores.json")
        ("gt", po::value(&gt_file), "one ground-truth .label file (with --pred)")
        ("pred", po::value(&pred_file), "one prediction .label file (with --gt)")
        ("map-unknown-to-unlabeled", "evaluate raw ids missing from learning_map as unlabeled instead of failing")
        ("threads", po::value(&threads)->default_value(0), "worker threads (0: all cores)");
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    const bool pair_mode = !gt_file.empty() || !pred_file.empty();
    if (pair_mode) {
      if (gt_file.empty() || pred_file.empty()) throw tools::UsageError{"--gt and --pred go together"};
      if (!dataset.empty() || !predictions.empty() || !split.empty() || !sequences_text.empty())
        throw tools::UsageError{"--gt/--pred evaluate one pair; do not combine them with --dataset, --predictions, "
                                "--split or --sequences"};
    } else {
      if (dataset.empty() || predictions.empty())
        throw tools::UsageError{"need --dataset and --predictions (or --gt and --pred)"};
      if (!split.empty() && !sequences_text.empty()) throw tools::UsageError{"give --split or --sequences, not both"};
      if (!split.empty() && split != "train" && split != "valid" && split != "test")
        throw tools::UsageError{"--split must be train, valid or test, not '" + split + "'"};
    }
    if (min_points < 0) throw tools::UsageError{"--min-inst-points must be >= 0"};

    const ClassConfig config = config_path.empty() ? ClassConfig::loadDefault() : ClassConfig::load(config_path);
    PanopticEvaluatorOptions options;
    options.min_points = min_points;
    if (vm->count("map-unknown-to-unlabeled")) options.unknown_raw_ids = UnknownRawIds::MapToUnlabeled;

    PanopticResults results;
    if (pair_mode) {
      if (!output.empty()) {
        tools::refuseOverwrite(gt_file, (fs::path(output) / "scores.txt").string());
        tools::refuseOverwrite(pred_file, (fs::path(output) / "scores.txt").string());
      }
      PanopticEvaluator evaluator(config, options);
      LabelBuffers buffers;
      addPair(evaluator, {gt_file, pred_file}, buffers);
      results = evaluator.results();
      std::printf("%s against %s: %lld points, min_points %d\n", pred_file.c_str(), gt_file.c_str(), results.points,
                  min_points);
    } else {
      const std::vector<int> sequences =
          sequences_text.empty() ? config.split(split.empty() ? "valid" : split) : parseSequenceList(sequences_text);
      if (sequences.empty()) throw Error("the split '" + split + "' of " + config.source() + " has no sequences");
      const std::vector<ScanPair> pairs = pairFiles(dataset, predictions, sequences);
      const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
      results = evaluateAll(pairs, config, options, threads ? threads : cores).results();
      std::string seq_list;
      for (int s : sequences) seq_list += (seq_list.empty() ? "" : ",") + sequenceName(s);
      std::printf("%lld scans of sequences %s (%lld points), min_points %d\n", results.scans, seq_list.c_str(),
                  results.points, min_points);
    }
    std::printf("\n%s\n%s", formatSummaryTable(results).c_str(), formatClassTable(results).c_str());
    if (!output.empty()) writeOutputs(output, results);
    return 0;
  });
}
