// map_tool: inspect, export and merge landmark map files.
//
//   map_tool info FILE                                   summary; last line is one JSON object
//   map_tool export FILE --format csv|json [--out FILE]  every landmark's signature
//   map_tool merge A B --out C [--transform ...] [--config YAML]  B merged into A's frame
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "map_merge_tool.hpp"
#include "signature_slam/display/colour_display.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace {

using signature_slam::Landmark;
using signature_slam::MapStore;

constexpr const char* kUsage =
    "usage: map_tool info FILE\n"
    "       map_tool export FILE --format csv|json [--out FILE]\n"
    "       map_tool merge A B --out C [--transform X,Y,YAW | X,Y,Z,QX,QY,QZ,QW] [--config YAML]\n"
    "info prints a summary whose last line is one line of JSON (landmarks, file_bytes,\n"
    "bytes_per_landmark, schema_version, colour_bins, next_id, bbox); export writes every\n"
    "landmark (id, stamps in ns, observations, weight, mean in m, covariance upper triangle in\n"
    "m^2, lambda, colour probabilities; JSON also display_rgb in [0, 1], the colour rviz shows)\n"
    "to stdout or --out.\n"
    "merge writes to C the landmarks of A and of B moved into A's frame: one seen in both is\n"
    "merged, one seen in only one is kept. The transform T_A_B is --transform (planar x, y, yaw\n"
    "or a 6-DoF pose, in m and rad) or, by default, found by the relocalisation search of B's\n"
    "landmarks in A (the sections decision, relocalization, ekf/pose_model and\n"
    "pipeline/map_landmark_std of --config); without a consistent transform it refuses (exit\n"
    "1). A merge of a map with itself writes A unchanged. The last line is one JSON object.\n";

// Shortest text that reads back as the same float (9 significant digits).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// `text` as a JSON string literal.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string vec3(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + "," + num(v.y()) + "," + num(v.z()) + "]";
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
  std::ostringstream json;
  json << "{\"file\":" << quoted(path) << ",\"landmarks\":" << map.size()
       << ",\"file_bytes\":" << bytes << ",\"bytes_per_landmark\":"
       << (map.size() > 0 ? num(static_cast<double>(bytes) / static_cast<double>(map.size()))
                          : "null")
       << ",\"schema_version\":" << MapStore::kSchemaVersion
       << ",\"colour_bins\":" << map.colour_bins() << ",\"next_id\":" << map.next_id()
       << ",\"bbox\":"
       << (map.size() > 0 ? "{\"min\":" + vec3(box.min) + ",\"max\":" + vec3(box.max) + "}"
                          : "null")
       << "}";
  std::cout << json.str() << std::endl;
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

void write_json(const MapStore& map, std::ostream& out) {
  out << "{\"schema_version\":" << MapStore::kSchemaVersion << ",\"landmarks\":[";
  bool first = true;
  for (const Landmark& lm : map.all()) {
    out << (first ? "\n" : ",\n") << "{\"id\":" << lm.id << ",\"first_seen_ns\":" << lm.first_seen
        << ",\"last_seen_ns\":" << lm.last_seen << ",\"observations\":" << lm.observations
        << ",\"weight\":" << num(lm.weight) << ",\"mean\":" << vec3(lm.mean.cast<double>())
        << ",\"covariance\":[";
    for (int k = 0; k < 9; ++k) out << (k ? "," : "") << num(lm.covariance(k / 3, k % 3));
    out << "],\"lambda\":" << num(lm.lambda) << ",\"colour_probs\":[";
    for (Eigen::Index j = 0; j < lm.colour_probs.size(); ++j) {
      out << (j ? "," : "") << num(lm.colour_probs[j]);
    }
    out << "],\"display_rgb\":"
        << vec3(signature_slam::display_colour(lm.colour_probs).cast<double>()) << "}";
    first = false;
  }
  out << "\n]}\n";
}

int export_map(const std::string& path, const signature_slam::cli::Args& args) {
  const std::string format = args.require("format");
  if (format != "csv" && format != "json") {
    throw std::invalid_argument("--format must be csv or json, not '" + format + "'");
  }
  const MapStore map = MapStore::load(path);
  std::ofstream file;
  if (args.has("out")) {
    file.open(args.get("out"));
    if (!file) throw std::runtime_error("cannot write " + args.get("out"));
  }
  std::ostream& out = args.has("out") ? file : std::cout;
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
  return signature_slam::cli::run_tool("map_tool", [&] {
    const signature_slam::cli::Args args(argc, argv, {});
    if (args.help()) {
      std::cout << kUsage;
      return 0;
    }
    const auto& words = args.positional();
    if (words.size() == 3 && words[0] == "merge") {
      args.allow_only({"out", "transform", "config"});
      return signature_slam::cli::merge(words[1], words[2], args);
    }
    if (words.size() != 2)
      throw std::invalid_argument("expected a command and a FILE\n" + std::string(kUsage));
    if (words[0] == "info") {
      args.allow_only({});
      return info(words[1]);
    }
    if (words[0] == "export") {
      args.allow_only({"format", "out"});
      return export_map(words[1], args);
    }
    throw std::invalid_argument("unknown command '" + words[0] + "'\n" + kUsage);
  });
}
