// cluster_cloud: features, segmentation and one sampler step on one PCD (the clustering-quality
// tool), and PCL's supervoxels + LCCP on the same PCD scored the same way (the peer).
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "config_file.hpp"
#include "json.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/eval/lccp_reference.hpp"
#include "signature_slam/eval/scene_evaluation.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/pipeline/run_statistics.hpp"

namespace {

using namespace signature_slam;

const char* const kDescription =
    "  Runs the feature stage, the segmentation and one step of the SMC sampler on one PCD (the\n"
    "  map frame is the sensor frame). --config reads the features, segmentation, sampler and\n"
    "  pipeline (seed) sections of a YAML file.\n"
    "  YAML file. --evaluate scores the clusters against the PCD's `label` field (mOSD object\n"
    "  level: table parts one class, label L >= 20 object L / 10) on the voxels whose majority\n"
    "  label is an object; points the pipeline dropped count as one extra cluster. It also gives\n"
    "  the log posterior (sampler.hpp, log_partition_posterior) of the output, of the objects\n"
    "  and of the output with each row that straddles moved to its object: above the output's\n"
    "  the sampler missed a better partition, below it the model prefers the output.\n"
    "  --colour-within-objects (an oracle, with --evaluate) counts each colour signature over\n"
    "  neighbours of the point's own labelled object (a cloud without colour has none to count).\n"
    "  --lccp (with --evaluate) also runs PCL's supervoxels + LCCP (lccp_reference.hpp) on the\n"
    "  finite points and scores its segments the same way, timed in the same run.\n"
    "  --repeat N runs ours and LCCP N times each on the scene (a fresh sampler, the same seed\n"
    "  every time) and gives the median times under `ms` (a running pipeline's per-frame cost)\n"
    "  and the first run's under `ms_first` (it also pays thread start-up and first-touch\n"
    "  memory). The outputs are the first run's.\n"
    "  --out writes the output points coloured by cluster. The last line is one JSON object.";

struct Options {
  std::string pcd, config, out;
  bool evaluate = false, colour_within_objects = false, lccp = false;
  int repeat = 1;  // runs of ours and of LCCP; times are their medians
};

// One run of ours on the scene: features, segmentation, one sampler step, and their times (ms).
struct Clustering {
  FeatureResult features;
  std::vector<std::int64_t> objects;  // per row, its labelled object (with --evaluate)
  SegmentationStats segmentation;
  FrameResult clustering;
  double sampling_ms = 0.0;

  double total_ms() const { return features.ms.total + segmentation.ms + sampling_ms; }
};

Clustering cluster(const Validated<PipelineConfig>& config, const RawCloud& cloud,
                   const Options& o) {
  const FeatureExtractor extractor(config.section(&PipelineConfig::features));
  const Segmenter segmenter(config.section(&PipelineConfig::segmentation), config->features.leaf);
  SmcSampler sampler(config.section(&PipelineConfig::sampler));
  Rng rng(static_cast<Rng::result_type>(config->pipeline.seed));
  Clustering out;
  out.features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  if (o.evaluate) out.objects = object_of_rows(cloud, out.features, mosd_object_label);
  if (o.colour_within_objects && out.features.colour) {
    out.features.obs.colour_counts =
        colour_signatures_within_groups(out.features.obs, out.features.rgb, out.objects);
  }
  out.segmentation = segmenter.segment(cloud, out.features);
  const Stopwatch sampling;
  out.clustering = sampler.step(out.features.obs, rng);
  out.sampling_ms = sampling.ms();
  return out;
}

// Per run, the time of each stage and their total (ms); as JSON, the medians over the runs.
struct Times {
  std::vector<double> features, segmentation, sampling, total;

  void add(const Clustering& r) {
    features.push_back(r.features.ms.total);
    segmentation.push_back(r.segmentation.ms);
    sampling.push_back(r.sampling_ms);
    total.push_back(r.total_ms());
  }
};

cli::Json median_times(const Times& t) {
  const auto& [features, segmentation, sampling, total] = t;
  return {{"features", quantile(features, 0.5)},
          {"segmentation", quantile(segmentation, 0.5)},
          {"sampling", quantile(sampling, 0.5)},
          {"total", quantile(total, 0.5)}};
}

bool is_object(std::int64_t object) {
  return object >= 2;
}

// log p(z, x) of the output, of the objects, and of the output without straddling rows.
cli::Json log_posteriors(const FeatureResult& features, const FrameResult& clustering,
                         const std::vector<std::int64_t>& objects, const SamplerConfig& config) {
  const std::vector<std::int64_t> output = cluster_of_rows(features, clustering.clusters);
  const auto score = [&](const std::vector<std::int64_t>& partition) {
    return log_partition_posterior(features.obs, partition, config);
  };
  return {{"output", score(output)},
          {"objects", score(objects)},
          {"output_without_straddling", score(without_straddling(output, objects, is_object))}};
}

// PCL's supervoxels + LCCP on the finite points of `cloud`, scored like the clusters.
cli::Json lccp_scores(const RawCloud& cloud, double leaf, int repeat) {
  std::vector<std::uint32_t> segments;
  std::vector<double> ms;
  for (int r = 0; r < repeat; ++r) {
    const Stopwatch watch;
    segments = lccp_segment(cloud);
    ms.push_back(watch.ms());
  }
  const std::vector<std::int64_t> labels(segments.begin(), segments.end());
  const SceneScores s = evaluate_point_labels(cloud, labels, leaf, mosd_object_label, is_object);
  return {{"ari", s.scores.ari},
          {"homogeneity", s.scores.homogeneity},
          {"completeness", s.scores.completeness},
          {"clusters_on_objects", s.clusters},
          {"ms", quantile(ms, 0.5)},
          {"ms_first", ms.front()}};
}

int run(const Options& o) {
  const Validated<PipelineConfig> config = load_pipeline_config(cli::config_source(o.config));
  const RawCloud cloud = load_pcd(o.pcd);
  if (o.evaluate && cloud.labels.empty()) {
    throw std::invalid_argument(o.pcd + " has no label field to --evaluate against");
  }
  if (o.colour_within_objects && !o.evaluate) {
    throw std::invalid_argument("--colour-within-objects needs --evaluate");
  }
  Clustering first = cluster(config, cloud, o);
  Times times, first_times;
  times.add(first);
  first_times.add(first);
  for (int r = 1; r < o.repeat; ++r) times.add(cluster(config, cloud, o));
  FeatureResult& features = first.features;
  const FrameResult& clustering = first.clustering;
  cli::Json out;
  out["clusters"] = clustering.clusters.size();
  out["points"] = features.obs.size();
  out["segments"] = first.segmentation.segments;
  if (o.evaluate) {
    const SceneScores s = evaluate_scene(cloud, features, clustering.clusters,
                                         config->features.leaf, mosd_object_label, is_object);
    out["ari"] = s.scores.ari;
    out["homogeneity"] = s.scores.homogeneity;
    out["completeness"] = s.scores.completeness;
    out["objects"] = s.objects;
    out["evaluated_voxels"] = s.voxels;
    out["clusters_on_objects"] = s.clusters;
    out["log_posterior"] = log_posteriors(features, clustering, first.objects, config->sampler);
  }
  if (o.lccp) out["lccp"] = lccp_scores(cloud, config->features.leaf, o.repeat);
  if (!o.out.empty()) {
    features.rgb = cluster_rgb(features.obs.size(), clustering.clusters, 60);
    save_features_pcd(o.out, features);
  }
  out["ms"] = median_times(times);
  out["ms_first"] = median_times(first_times);
  cli::print_line(out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "cluster_cloud");
  Options o;
  app.add_option("--pcd", o.pcd, "PCD file")->required();
  app.add_option("--config", o.config, "YAML file (features, sampler, pipeline sections)");
  auto* evaluate = app.add_flag("--evaluate", o.evaluate, "score against the label field");
  app.add_flag("--colour-within-objects", o.colour_within_objects,
               "with --evaluate: colour signatures within each labelled object (an oracle)")
      ->needs(evaluate);
  app.add_flag("--lccp", o.lccp, "with --evaluate: PCL's supervoxels + LCCP scored the same way")
      ->needs(evaluate);
  app.add_option("--repeat", o.repeat, "runs of ours and of LCCP; times are their medians")
      ->check(CLI::Range(1, 1000));
  app.add_option("--out", o.out, "PCD of the output points coloured by cluster");
  return cli::run_tool(app, argc, argv, [&] { return run(o); });
}
