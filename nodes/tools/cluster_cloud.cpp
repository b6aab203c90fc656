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
    "  --out writes the output points coloured by cluster. The last line is one JSON object.";

struct Options {
  std::string pcd, config, out;
  bool evaluate = false, colour_within_objects = false, lccp = false;
};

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
cli::Json lccp_scores(const RawCloud& cloud, double leaf) {
  const Stopwatch watch;
  const std::vector<std::uint32_t> segments = lccp_segment(cloud);
  const double ms = watch.ms();
  const std::vector<std::int64_t> labels(segments.begin(), segments.end());
  const SceneScores s = evaluate_point_labels(cloud, labels, leaf, mosd_object_label, is_object);
  return {{"ari", s.scores.ari},
          {"homogeneity", s.scores.homogeneity},
          {"completeness", s.scores.completeness},
          {"clusters_on_objects", s.clusters},
          {"ms", ms}};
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
  const FeatureExtractor extractor(config.section(&PipelineConfig::features));
  const Segmenter segmenter(config.section(&PipelineConfig::segmentation), config->features.leaf);
  SmcSampler sampler(config.section(&PipelineConfig::sampler));
  Rng rng(static_cast<Rng::result_type>(config->pipeline.seed));
  FeatureResult features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  const std::vector<std::int64_t> objects =
      o.evaluate ? object_of_rows(cloud, features, mosd_object_label) : std::vector<std::int64_t>{};
  if (o.colour_within_objects && features.colour) {
    features.obs.colour_counts =
        colour_signatures_within_groups(features.obs, features.rgb, objects);
  }
  const SegmentationStats segmentation = segmenter.segment(cloud, features);
  const Stopwatch sampling;
  const FrameResult clustering = sampler.step(features.obs, rng);
  const double sampling_ms = sampling.ms();
  cli::Json out;
  out["clusters"] = clustering.clusters.size();
  out["points"] = features.obs.size();
  out["segments"] = segmentation.segments;
  if (o.evaluate) {
    const SceneScores s = evaluate_scene(cloud, features, clustering.clusters,
                                         config->features.leaf, mosd_object_label, is_object);
    out["ari"] = s.scores.ari;
    out["homogeneity"] = s.scores.homogeneity;
    out["completeness"] = s.scores.completeness;
    out["objects"] = s.objects;
    out["evaluated_voxels"] = s.voxels;
    out["clusters_on_objects"] = s.clusters;
    out["log_posterior"] = log_posteriors(features, clustering, objects, config->sampler);
  }
  if (o.lccp) out["lccp"] = lccp_scores(cloud, config->features.leaf);
  if (!o.out.empty()) {
    features.rgb = cluster_rgb(features.obs.size(), clustering.clusters, 60);
    save_features_pcd(o.out, features);
  }
  out["ms"] = {{"features", features.ms.total},
               {"segmentation", segmentation.ms},
               {"sampling", sampling_ms},
               {"total", features.ms.total + segmentation.ms + sampling_ms}};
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
  app.add_option("--out", o.out, "PCD of the output points coloured by cluster");
  return cli::run_tool(app, argc, argv, [&] { return run(o); });
}
