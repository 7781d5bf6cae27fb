// smac_infer: panoptic predictions for a SemanticKITTI-layout dataset, written as
// <output>/sequences/NN/predictions/<scan>.label (raw ids | instance << 16), the files
// smac_evaluate and the reference evaluator read. Resumable: scans whose prediction
// exists are skipped; every file is written to a temporary name and renamed.
// --rank R --world-size N segments the share of rank R: the scans of the chosen sequences,
// in order (sequences as given, scans by name), numbered from 0, those whose number is R
// modulo N. The N shares together are the single-process run; each is resumable alone.
// --batch N runs N scans through the network at once; --max-memory-mb caps the
// estimated peak memory of a batch (default: half the physical memory): the batch is
// made smaller to fit, and a scan that alone does not fit is refused before any work.
// --workers W segments W scans at once (default: one per core), each worker with its own
// pipeline and --threads threads; the scans/s and the share of the cores kept busy are printed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <time.h>

#include <boost/program_options.hpp>

#include "common/group_options.h"
#include "common/parse_options.h"
#include "common/progress_bar.h"
#include "common/tool_main.h"
#include "pcl_smac/core/io/dataset.h"
#include "pcl_smac/core/error.h"
#include "pcl_smac/core/io/formats.h"
#include "pcl_smac/core/io/limits.h"
#include "pcl_smac/core/pipeline/memory_budget.h"
#include "pcl_smac/core/pipeline/oracle_backend.h"
#include "pcl_smac/core/pipeline/panoptic_pipeline.h"
#include "pcl_smac/core/pipeline/threads.h"
#include "pcl_smac/facade_support.h"

namespace po = boost::program_options;
using namespace pcl_smac;

namespace {
/// CPU time of the whole process (all threads), seconds.
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  return tools::runTool("smac_infer", [&]() {
    std::string dataset_root, output, sequences_text, backend, model, sensor, params_path;
    unsigned threads = 0;
    std::size_t batch = 1, max_memory_mb = 0, workers = 0;
    po::options_description opts("Usage: smac_infer --dataset D --output P [options]");
    opts.add_options()("help,h", "show this help")
        ("dataset", po::value(&dataset_root), "SemanticKITTI-layout root (D/sequences/NN/velodyne/*.bin)")
        ("output", po::value(&output), "prediction root (P/sequences/NN/predictions/*.label)")
        ("sequences", po::value(&sequences_text), "sequences, e.g. 08 or 0-7,9 (default: every sequence in D)")
        ("backend", po::value(&backend)->default_value("smac"), "instance backend: smac, bfs, hdbscan, meanshift, euclidean")
        ("model", po::value(&model), "model file (default: the shipped model)")
        ("sensor", po::value(&sensor), "sensor preset or YAML (default: the model's)")
        ("params", po::value(&params_path), "pipeline parameters YAML")
        ("oracle", "use each scan's ground-truth labels instead of the network (instance step alone)")
        ("workers", po::value(&workers)->default_value(0), "scans segmented at once, each by its own pipeline (0 = one per core)")
        ("threads", po::value(&threads)->default_value(0), "threads per worker (0 = the cores shared among the workers)")
        ("batch", po::value(&batch)->default_value(1), "scans per network pass (made smaller to fit --max-memory-mb)")
        ("max-memory-mb", po::value(&max_memory_mb)->default_value(0),
         "estimated peak memory of a batch, MB (0 = half the physical memory)");
    tools::GroupOptions group;
    tools::addGroupOptions(opts, group, false);
    const std::optional<po::variables_map> vm = tools::parseOptions(argc, argv, opts);
    if (!vm) return 0;  // --help
    tools::resolveGroupOptions(group, false);
    if (dataset_root.empty() || output.empty()) throw tools::UsageError{"need --dataset and --output"};
    if (batch < 1) throw tools::UsageError{"--batch must be at least 1"};
    const SemanticKittiDataset dataset(dataset_root);
    if (samePath(dataset_root, output)) throw Error(output + ": the output must not be the dataset itself");
    const std::vector<int> sequences = sequences_text.empty() ? dataset.sequences() : parseSequenceList(sequences_text);
    const bool oracle = vm->count("oracle") > 0;

    struct Job {
      int sequence;
      std::string name;
    };
    std::vector<Job> todo;
    std::size_t done_before = 0, number = 0;
    for (const int seq : sequences) {
      const auto names = dataset.scanNames(seq);
      if (names.empty()) throw Error(dataset.root() + ": sequence " + sequenceName(seq) + " has no scans");
      for (const auto& name : names) {
        if (number++ % static_cast<std::size_t>(group.world_size) != static_cast<std::size_t>(group.rank)) continue;
        if (oracle && !dataset.hasLabels(seq, name)) throw fileError(dataset.labelPath(seq, name), "missing (needed by --oracle)");
        if (std::filesystem::exists(predictionPath(output, seq, name))) ++done_before;
        else todo.push_back({seq, name});
      }
    }
    if (group.world_size > 1)
      std::fprintf(stderr, "smac_infer: rank %d of %d: scans number %d modulo %d of %zu\n", group.rank, group.world_size,
                   group.rank, group.world_size, number);
    std::fprintf(stderr, "smac_infer: %zu scans to segment, %zu already done\n", todo.size(), done_before);

    const ClassConfig classes = ClassConfig::loadDefault();
    PanopticParams params = params_path.empty() ? PanopticParams() : PanopticParams::load(params_path);
    params.instance.backend = backend;
    std::shared_ptr<SemanticBackend> net;
    if (!oracle) {
      const std::string path = model.empty() ? defaultModelPath() : model;
      if (path.empty()) throw Error("no --model given and no shipped model in <data>/models");
      net = loadModelBackend(path);
    }
    const SensorParams projection =
        !sensor.empty() ? SensorParams::fromNameOrFile(sensor) : (net ? net->sensor() : SensorParams::hdl64());

    // The memory plan, from the largest scan to do (its size gives its points) before any work.
    // A scan over the point limit is refused here as readBin would refuse it.
    const ScanLimits limits = ScanLimits::defaults();
    std::size_t max_points = 0;
    for (const Job& job : todo) {
      const std::string path = dataset.scanPath(job.sequence, job.name);
      const auto points = static_cast<std::size_t>(std::filesystem::file_size(path) / 16);
      if (points > limits.max_points) {
        Cloud refused;
        readBin(path, refused, limits);  // throws, naming the file, its points and the limit
      }
      max_points = std::max(max_points, points);
    }
    const std::size_t max_bytes = max_memory_mb > 0 ? max_memory_mb * 1024 * 1024 : defaultBatchMemoryBytes();
    // The network's pipeline (with the oracle, a backend per scan: batches of one scan,
    // planned with a stand-in).
    const PanopticPipeline planner(net ? net : std::make_shared<GroundTruthOracleBackend>(
                                                   Cloud(), std::vector<std::uint32_t>(), classes, projection),
                                   classes, params, projection);
    const std::string what = "one " + std::to_string(projection.height) + " x " + std::to_string(projection.width) +
                             " scan of " + std::to_string(max_points) + " points";
    // Workers segment scans concurrently, each with its own pipeline and its share of the
    // cores: the network gains little from a second thread on one scan (docs/network.md,
    // "Batch inference"), so two scans at once use two cores better than one scan on two.
    const auto cores = static_cast<unsigned>(availableCores());
    std::size_t worker_count = std::clamp<std::size_t>(workers ? workers : cores, 1, std::max<std::size_t>(1, todo.size()));
    if (!todo.empty()) {
      const std::size_t requested = oracle ? 1 : batch;
      // Every worker holds a batch: fewer workers while one scan each does not fit, then the
      // batch fitted to a worker's share (a scan that alone does not fit is refused here).
      while (worker_count > 1 && worker_count * planner.estimateBatchBytes(1, max_points) > max_bytes) --worker_count;
      batch = fitBatchToMemory(requested, max_bytes / worker_count,
                               [&](std::size_t b) { return planner.estimateBatchBytes(b, max_points); }, what);
      std::fprintf(stderr, "smac_infer: batches of %zu scan(s) (asked %zu); estimated %.1f MB per scan, %.1f MB per batch, limit %.1f MB\n",
                   batch, requested, planner.estimateBatchBytes(1, max_points) / 1048576.0,
                   planner.estimateBatchBytes(batch, max_points) / 1048576.0, max_bytes / 1048576.0);
    }
    const int threads_per_worker =
        threads ? static_cast<int>(threads) : std::max(1, static_cast<int>(cores / worker_count));
    if (net) net->setNumberOfThreads(threads_per_worker);
    std::fprintf(stderr, "smac_infer: %zu worker(s), %d thread(s) each\n", worker_count, threads_per_worker);

    tools::ProgressBar bar("segmenting", todo.size(), "scans");
    std::atomic<std::size_t> next_job{0};
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::exception_ptr first_error;
    const auto work = [&](std::size_t worker) {
      try {
        // Worker 0 uses the planner's backend; the others load their own copy of the model.
        std::shared_ptr<SemanticBackend> own = net;
        if (net && worker > 0) {
          own = loadModelBackend(model.empty() ? defaultModelPath() : model);
          own->setNumberOfThreads(threads_per_worker);
        }
        std::optional<PanopticPipeline> pipeline;
        if (own) pipeline.emplace(own, classes, params, projection);
        if (pipeline) pipeline->setNumberOfThreads(threads_per_worker);
        while (!failed) {
          const std::size_t first = next_job.fetch_add(batch);
          if (first >= todo.size()) break;
          const std::size_t count = std::min(batch, todo.size() - first);
          std::vector<Cloud> clouds(count);
          std::vector<const Cloud*> views;
          for (std::size_t k = 0; k < count; ++k) {
            readBin(dataset.scanPath(todo[first + k].sequence, todo[first + k].name), clouds[k]);
            views.push_back(&clouds[k]);
          }
          std::vector<PanopticResult> results;
          if (oracle) {
            const Job& job = todo[first];
            auto truth = std::make_shared<GroundTruthOracleBackend>(
                clouds[0], readLabels(dataset.labelPath(job.sequence, job.name), static_cast<long long>(clouds[0].size())),
                classes, projection);
            PanopticPipeline oracle_pipeline(truth, classes, params, projection);
            oracle_pipeline.setNumberOfThreads(threads_per_worker);
            results.push_back(oracle_pipeline.segment(clouds[0]));
          } else {
            results = pipeline->segmentBatch(views);
          }
          for (std::size_t k = 0; k < count; ++k) {
            const Job& job = todo[first + k];
            std::vector<std::uint32_t> labels = results[k].labels;
            if (labels.size() != clouds[k].size())
              throw Error(dataset.scanPath(job.sequence, job.name) + ": segmentation returned " +
                          std::to_string(labels.size()) + " labels for " + std::to_string(clouds[k].size()) + " points");
            for (std::size_t i = 0; i < labels.size(); ++i) {  // as the PCL facade: no label on non-finite points
              const auto& p = clouds[k][i];
              if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) labels[i] = 0;
            }
            const std::string out = predictionPath(output, job.sequence, job.name);
            std::filesystem::create_directories(std::filesystem::path(out).parent_path());
            writeLabels(out, labels);
            bar.advance();
          }
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    };
    const auto cpu_start = processCpuSeconds();
    const auto wall_start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < worker_count; ++w) pool.emplace_back(work, w);
    work(0);
    for (auto& t : pool) t.join();
    if (first_error) std::rethrow_exception(first_error);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const double cpu = processCpuSeconds() - cpu_start;
    bar.finish();
    std::printf("segmented %zu scans (%.2f scans/s; CPU %.1f s in %.1f s of wall time: %.2f of %u cores busy), %zu were "
                "already done; predictions under %s\n",
                todo.size(), wall > 0 ? todo.size() / wall : 0.0, cpu, wall, wall > 0 ? cpu / wall : 0.0, cores,
                done_before, output.c_str());
    return 0;
  });
}
