// map_tool: inspect and export a landmark map file.
//
//   map_tool info FILE                                   summary; last line is one JSON object
//   map_tool export FILE --format csv|json [--out FILE]  every landmark's signature
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace {

using signature_slam::Landmark;
using signature_slam::MapStore;

namespace cli = signature_slam::cli;

constexpr const char* kDescription =
    "info prints a summary whose last line is one line of JSON (landmarks, file_bytes,\n"
    "bytes_per_landmark, schema_version, colour_bins, next_id, bbox); export writes every\n"
    "landmark (id, stamps in ns, observations, weight, mean in m, covariance upper triangle in\n"
    "m^2, lambda, colour probabilities; JSON also display_rgb in [0, 1], the colour rviz shows)\n"
    "to stdout or --out.";

// Shortest text that reads back as the same float (9 significant digits).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

cli::Json vec3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

long long file_bytes(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw std::runtime_error("cannot stat " + path);
  return static_cast<long long>(st.st_size);
}

int info(const std::string& path) {
  const MapStore map = MapStore::load(path);
  const long long bytes = file_bytes(path);
  const signature_slam::Box3 box = map.bounds();
  std::cout << "map " << path << ": " << map.size() << " landmarks, " << bytes << " bytes, "
            << "colour bins " << map.colour_bins() << ", next id " << map.next_id() << "\n";
  cli::Json json = {{"file", path},
                    {"landmarks", map.size()},
                    {"file_bytes", bytes},
                    {"bytes_per_landmark", nullptr},
                    {"schema_version", MapStore::kSchemaVersion},
                    {"colour_bins", map.colour_bins()},
                    {"next_id", map.next_id()},
                    {"bbox", nullptr}};
  if (map.size() > 0) {
    json["bytes_per_landmark"] = static_cast<double>(bytes) / static_cast<double>(map.size());
    json["bbox"] = {{"min", vec3(box.min)}, {"max", vec3(box.max)}};
  }
  cli::print_line(json);
  return 0;
}

std::string fields(const Landmark& lm, const char* sep) {
  std::string s = std::to_string(lm.id) + sep + std::to_string(lm.first_seen) + sep +
                  std::to_string(lm.last_seen) + sep + std::to_string(lm.observations) + sep +
                  num(lm.weight);
  for (int i = 0; i < 3; ++i) s += sep + num(lm.mean[i]);
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) s += sep + num(lm.covariance(r, c));
  return s + sep + num(lm.lambda);
}

void write_csv(const MapStore& map, std::ostream& out) {
  out << "id,first_seen_ns,last_seen_ns,observations,weight,mean_x,mean_y,mean_z,cov_xx,cov_xy,"
         "cov_xz,cov_yy,cov_yz,cov_zz,lambda";
  for (int j = 0; j < map.colour_bins(); ++j) out << ",colour_" << j;
  out << "\n";
  for (const Landmark& lm : map.all()) {
    out << fields(lm, ",");
    for (Eigen::Index j = 0; j < lm.colour_probs.size(); ++j) out << "," << num(lm.colour_probs[j]);
    out << "\n";
  }
}

// Floats as doubles: the JSON reads back as the stored float32 values.
void write_json(const MapStore& map, std::ostream& out) {
  cli::Json landmarks = cli::Json::array();
  for (const Landmark& lm : map.all()) {
    cli::Json covariance = cli::Json::array();
    for (int k = 0; k < 9; ++k) covariance.push_back(double{lm.covariance(k / 3, k % 3)});
    cli::Json colour = cli::Json::array();
    for (Eigen::Index j = 0; j < lm.colour_probs.size(); ++j)
      colour.push_back(double{lm.colour_probs[j]});
    landmarks.push_back(
        {{"id", lm.id},
         {"first_seen_ns", lm.first_seen},
         {"last_seen_ns", lm.last_seen},
         {"observations", lm.observations},
         {"weight", double{lm.weight}},
         {"mean", vec3(lm.mean.cast<double>())},
         {"covariance", covariance},
         {"lambda", double{lm.lambda}},
         {"colour_probs", colour},
         {"display_rgb", vec3(signature_slam::display_colour(lm.colour_probs).cast<double>())}});
  }
  const cli::Json json = {{"schema_version", MapStore::kSchemaVersion}, {"landmarks", landmarks}};
  out << json.dump(0) << "\n";
}

int export_map(const std::string& path, const std::string& format, const std::string& out_path) {
  const MapStore map = MapStore::load(path);
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) throw std::runtime_error("cannot write " + out_path);
  }
  std::ostream& out = !out_path.empty() ? file : std::cout;
  if (format == "csv") {
    write_csv(map, out);
  } else {
    write_json(map, out);
  }
  out.flush();
  if (!out) throw std::runtime_error("writing the export failed");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "map_tool");
  app.require_subcommand(1);
  std::string path, format, out;
  CLI::App* info_cmd = app.add_subcommand("info", "summary; the last line is one JSON object");
  info_cmd->add_option("FILE", path, "map file")->required();
  CLI::App* export_cmd = app.add_subcommand("export", "every landmark's signature");
  export_cmd->add_option("FILE", path, "map file")->required();
  export_cmd->add_option("--format", format, "csv or json")
      ->required()
      ->check(CLI::IsMember({"csv", "json"}));
  export_cmd->add_option("--out", out, "file to write (default: stdout)");
  return cli::run_tool(app, argc, argv, [&] {
    return info_cmd->parsed() ? info(path) : export_map(path, format, out);
  });
}
