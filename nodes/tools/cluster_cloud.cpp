// cluster_cloud: features + one sampler step on one PCD (issue 4's quality tool).
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/colour_display.hpp"
#include "signature_slam/pcd_io.hpp"
#include "signature_slam/pipeline.hpp"
#include "signature_slam/scene_evaluation.hpp"
#include "signature_slam/stopwatch.hpp"
#include "signature_slam/yaml_params.hpp"

namespace {

using namespace signature_slam;

const char* const kUsage =
    "usage: cluster_cloud --pcd FILE [--config YAML] [--evaluate] [--out FILE.pcd]\n"
    "  Runs the feature stage and one step of the SMC sampler on one PCD (the map frame is the\n"
    "  sensor frame). --config reads the features, sampler and pipeline (seed) sections of a\n"
    "  YAML file. --evaluate scores the clusters against the PCD's `label` field (mOSD object\n"
    "  level: table parts one class, label L >= 20 object L / 10) on the voxels whose majority\n"
    "  label is an object; points the pipeline dropped count as one extra cluster. --out writes\n"
    "  the output points coloured by cluster. The last line is one JSON object.\n";

int run(const cli::Args& args) {
  PipelineConfig config;
  if (args.has("config"))
    config = load_pipeline_config(YamlParamSource::from_file(args.get("config")));
  const RawCloud cloud = load_pcd(args.require("pcd"));
  if (args.has("evaluate") && cloud.labels.empty()) {
    throw std::invalid_argument(args.get("pcd") + " has no label field to --evaluate against");
  }
  const FeatureExtractor extractor(config.features);
  SmcSampler sampler(config.sampler);
  Rng rng(static_cast<Rng::result_type>(config.pipeline.seed));
  const Stopwatch total;
  FeatureResult features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  const Stopwatch sampling;
  const FrameResult clustering = sampler.step(features.obs, rng);
  cli::JsonObject ms;
  ms.add("features", features.ms.total).add("sampling", sampling.ms()).add("total", total.ms());

  cli::JsonObject out;
  out.add("clusters", clustering.clusters.size()).add("points", features.obs.size());
  if (args.has("evaluate")) {
    const SceneScores s =
        evaluate_scene(cloud, features, clustering.clusters, config.features.leaf,
                       mosd_object_label, [](std::int64_t object) { return object >= 2; });
    out.add("ari", s.scores.ari).add("homogeneity", s.scores.homogeneity);
    out.add("completeness", s.scores.completeness).add("objects", s.objects);
    out.add("evaluated_voxels", s.voxels).add("clusters_on_objects", s.clusters);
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
    const cli::Args args(argc, argv, {"evaluate"});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only({"pcd", "config", "evaluate", "out"});
    return run(args);
  });
}
