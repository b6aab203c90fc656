// extract_features: the feature stage on one PCD file. Prints the counts and stage
// times as one line of JSON (the last line), and optionally writes the output points with their
// features as a PCD.
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "config_file.hpp"
#include "json.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace {

const char* const kDescription =
    "  Runs the feature stage (range crop, voxel grid, optional outlier and plane removal,\n"
    "  normals, FPFH, angular scalar, colour signature) on one PCD in the sensor frame (the map\n"
    "  frame is taken equal to it). --config reads the 'features' section of a YAML file;\n"
    "  --out writes the output points (x y z [rgb] angle voxel [colour]) as a binary PCD.\n"
    "  The last line printed is one JSON object with the point counts and stage times (ms).";

signature_slam::cli::Json json(const signature_slam::FeatureResult& r) {
  const auto& c = r.counts;
  const auto& t = r.ms;
  return {{"input_points", c.input_points},
          {"finite_points", c.finite_points},
          {"in_range_points", c.in_range_points},
          {"voxels", c.voxels},
          {"outliers_removed", c.outliers_removed},
          {"plane_points_removed", c.plane_points_removed},
          {"isolated_removed", c.isolated_removed},
          {"output_points", c.output_points},
          {"colour", r.colour},
          {"colour_bins", r.obs.colour_bins()},
          {"empty_reason", r.empty_reason},
          {"ms",
           {{"crop", t.crop},
            {"voxel", t.voxel},
            {"outliers", t.outliers},
            {"planes", t.planes},
            {"neighbours", t.neighbours},
            {"normals", t.normals},
            {"fpfh", t.fpfh},
            {"colour", t.colour},
            {"total", t.total}}}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "extract_features");
  std::string pcd, config_path, out;
  app.add_option("--pcd", pcd, "PCD file")->required();
  app.add_option("--config", config_path, "YAML file with a 'features' section");
  app.add_option("--out", out, "binary PCD of the output points and their features");
  return signature_slam::cli::run_tool(app, argc, argv, [&]() {
    const signature_slam::FeatureExtractor extractor(
        signature_slam::load_config<signature_slam::FeaturesConfig>(
            signature_slam::cli::config_source(config_path)));
    const signature_slam::RawCloud cloud = signature_slam::load_pcd(pcd);
    const signature_slam::FeatureResult result =
        extractor.extract(cloud, Eigen::Isometry3d::Identity());
    if (!out.empty()) signature_slam::save_features_pcd(out, result);
    signature_slam::cli::print_line(json(result));
    return 0;
  });
}
