// extract_features: the feature stage (issue 3) on one PCD file. Prints the counts and stage
// times as one line of JSON (the last line), and optionally writes the output points with their
// features as a PCD.
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace {

const char* const kUsage =
    "usage: extract_features --pcd FILE [--config YAML] [--out FILE.pcd]\n"
    "  Runs the feature stage (range crop, voxel grid, optional outlier and plane removal,\n"
    "  normals, FPFH, angular scalar, colour signature) on one PCD in the sensor frame (the map\n"
    "  frame is taken equal to it). --config reads the 'features' section of a YAML file;\n"
    "  --out writes the output points (x y z [rgb] angle voxel [colour]) as a binary PCD.\n"
    "  The last line printed is one JSON object with the point counts and stage times (ms).\n";

std::string json(const signature_slam::FeatureResult& r) {
  const auto& c = r.counts;
  const auto& t = r.ms;
  char buffer[1024];
  std::snprintf(buffer, sizeof(buffer),
                "{\"input_points\": %zu, \"finite_points\": %zu, \"in_range_points\": %zu, "
                "\"voxels\": %zu, \"outliers_removed\": %zu, \"plane_points_removed\": %zu, "
                "\"isolated_removed\": %zu, \"output_points\": %zu, \"colour\": %s, "
                "\"colour_bins\": %d, \"empty_reason\": \"%s\", \"ms\": {\"voxel\": %.3f, "
                "\"outliers\": %.3f, \"planes\": %.3f, \"neighbours\": %.3f, "
                "\"normals\": %.3f, \"fpfh\": %.3f, \"colour\": %.3f, \"total\": %.3f}}",
                c.input_points, c.finite_points, c.in_range_points, c.voxels, c.outliers_removed,
                c.plane_points_removed, c.isolated_removed, c.output_points,
                r.colour ? "true" : "false", r.obs.colour_bins(), r.empty_reason.c_str(), t.voxel,
                t.outliers, t.planes, t.neighbours, t.normals, t.fpfh, t.colour, t.total);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  return signature_slam::cli::run_tool("extract_features", [&]() {
    const signature_slam::cli::Args args(argc, argv, {});
    if (args.help()) {
      std::printf("%s", kUsage);
      return 0;
    }
    args.allow_only({"pcd", "config", "out"});
    if (!args.positional().empty()) {
      throw std::invalid_argument("unexpected argument '" + args.positional().front() + "'");
    }
    signature_slam::FeaturesConfig config;
    if (args.has("config")) {
      signature_slam::load_config(signature_slam::YamlParamSource::from_file(args.get("config")),
                                  config);
    }
    const signature_slam::FeatureExtractor extractor(config);
    const signature_slam::RawCloud cloud = signature_slam::load_pcd(args.require("pcd"));
    const signature_slam::FeatureResult result =
        extractor.extract(cloud, Eigen::Isometry3d::Identity());
    if (args.has("out")) signature_slam::save_features_pcd(args.get("out"), result);
    std::printf("%s\n", json(result).c_str());
    return 0;
  });
}
