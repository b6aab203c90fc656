// cluster_cloud: features + one sampler step on one PCD (the clustering-quality tool).
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "config_file.hpp"
#include "json.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/eval/scene_evaluation.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace {

using namespace signature_slam;

const char* const kUsage =
    "usage: cluster_cloud --pcd FILE [--config YAML] [--evaluate [--colour-within-objects]]\n"
    "                     [--out FILE.pcd]\n"
    "  Runs the feature stage and one step of the SMC sampler on one PCD (the map frame is the\n"
    "  sensor frame). --config reads the features, sampler and pipeline (seed) sections of a\n"
    "  YAML file. --evaluate scores the clusters against the PCD's `label` field (mOSD object\n"
    "  level: table parts one class, label L >= 20 object L / 10) on the voxels whose majority\n"
    "  label is an object; points the pipeline dropped count as one extra cluster. It also gives\n"
    "  the log posterior (sampler.hpp, log_partition_posterior) of the output, of the objects\n"
    "  and of the output with each row that straddles moved to its object: above the output's\n"
    "  the sampler missed a better partition, below it the model prefers the output.\n"
    "  --colour-within-objects (an oracle, with --evaluate) counts each colour signature over\n"
    "  neighbours of the point's own labelled object (a cloud without colour has none to count).\n"
    "  --out writes the output points coloured by cluster. The last line is one JSON object.\n";

bool is_object(std::int64_t object) {
  return object >= 2;
}

// log p(z, x) of the output, of the objects, and of the output without straddling rows.
cli::JsonObject log_posteriors(const FeatureResult& features, const FrameResult& clustering,
                               const std::vector<std::int64_t>& objects,
                               const SamplerConfig& config) {
  const std::vector<std::int64_t> output = cluster_of_rows(features, clustering.clusters);
  const auto score = [&](const std::vector<std::int64_t>& partition) {
    return log_partition_posterior(features.obs, partition, config);
  };
  cli::JsonObject out;
  out.add("output", score(output)).add("objects", score(objects));
  out.add("output_without_straddling", score(without_straddling(output, objects, is_object)));
  return out;
}

int run(const cli::Args& args) {
  const Validated<PipelineConfig> config = load_pipeline_config(cli::config_source(args));
  const RawCloud cloud = load_pcd(args.require("pcd"));
  if (args.has("evaluate") && cloud.labels.empty()) {
    throw std::invalid_argument(args.get("pcd") + " has no label field to --evaluate against");
  }
  if (args.has("colour-within-objects") && !args.has("evaluate")) {
    throw std::invalid_argument("--colour-within-objects needs --evaluate");
  }
  const FeatureExtractor extractor(config.section(&PipelineConfig::features));
  SmcSampler sampler(config.section(&PipelineConfig::sampler));
  Rng rng(static_cast<Rng::result_type>(config->pipeline.seed));
  const Stopwatch total;
  FeatureResult features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  const std::vector<std::int64_t> objects = args.has("evaluate")
                                                ? object_of_rows(cloud, features, mosd_object_label)
                                                : std::vector<std::int64_t>{};
  if (args.has("colour-within-objects") && features.colour) {
    features.obs.colour_counts =
        colour_signatures_within_groups(features.obs, features.rgb, objects);
  }
  const Stopwatch sampling;
  const FrameResult clustering = sampler.step(features.obs, rng);
  cli::JsonObject ms;
  ms.add("features", features.ms.total).add("sampling", sampling.ms()).add("total", total.ms());

  cli::JsonObject out;
  out.add("clusters", clustering.clusters.size()).add("points", features.obs.size());
  if (args.has("evaluate")) {
    const SceneScores s = evaluate_scene(cloud, features, clustering.clusters,
                                         config->features.leaf, mosd_object_label, is_object);
    out.add("ari", s.scores.ari).add("homogeneity", s.scores.homogeneity);
    out.add("completeness", s.scores.completeness).add("objects", s.objects);
    out.add("evaluated_voxels", s.voxels).add("clusters_on_objects", s.clusters);
    out.add("log_posterior", log_posteriors(features, clustering, objects, config->sampler));
  }
  if (args.has("out")) {
    features.rgb = cluster_rgb(features.obs.size(), clustering.clusters, 60);
    save_features_pcd(args.get("out"), features);
  }
  out.add("ms", ms);
  std::printf("%s\n", out.str().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_tool("cluster_cloud", [&] {
    const cli::Args args(argc, argv, {"evaluate", "colour-within-objects"});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only({"pcd", "config", "evaluate", "colour-within-objects", "out"});
    return run(args);
  });
}
