// evaluate_trajectory: ATE and RPE of an estimated trajectory against a reference (ground
// truth), both TUM files, with evo's definitions (signature_slam/eval/trajectory_metrics.hpp).
#include <cstdio>
#include <fstream>
#include <string>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/eval/trajectory_metrics.hpp"

namespace {

using namespace signature_slam;

const char* const kUsage =
    "usage: evaluate_trajectory --ref GT.txt --est EST.txt [--max-diff S] [--align se3|sim3|none]\n"
    "                           [--delta N] [--delta-unit frames|m|s] [--pairs-out FILE.txt]\n"
    "  Pairs each pose of the shorter trajectory with the nearest stamp of the other within\n"
    "  --max-diff seconds (default 0.01), aligns the estimate onto the reference by least squares\n"
    "  (Umeyama; default se3, sim3 also fits a scale), then reports the ATE (distance between\n"
    "  paired positions) and the RPE (translation of (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) over steps of\n"
    "  --delta frames, metres travelled or seconds; default 1 frame). Figures equal evo's\n"
    "  `evo_ape -a` (-as for sim3) and `evo_rpe --delta N --delta_unit f|m`. --pairs-out writes\n"
    "  one line per pair: 't ref_x ref_y ref_z est_x est_y est_z ate' (aligned, m).\n"
    "  The last line is one JSON object.\n";

cli::JsonObject stats_json(const ErrorStats& s) {
  cli::JsonObject out;
  out.add("rmse", s.rmse).add("mean", s.mean).add("median", s.median).add("std", s.std);
  return out.add("min", s.min).add("max", s.max).add("count", s.count);
}

void print_stats(const char* name, const ErrorStats& s) {
  std::printf("%s (m, %zu): rmse %.6f  mean %.6f  median %.6f  std %.6f  min %.6f  max %.6f\n",
              name, s.count, s.rmse, s.mean, s.median, s.std, s.min, s.max);
}

void write_pairs(const std::string& path, const TrajectoryEvaluation& e) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("cannot write --pairs-out " + path);
  out << "# t ref_x ref_y ref_z est_x est_y est_z ate (m; estimate aligned)\n";
  char line[256];
  for (std::size_t k = 0; k < e.ate.size(); ++k) {
    const Eigen::Vector3d r = e.aligned.reference[k].pose.translation();
    const Eigen::Vector3d p = e.aligned.estimate[k].pose.translation();
    std::snprintf(line, sizeof line, " %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", r.x(), r.y(), r.z(),
                  p.x(), p.y(), p.z(), e.ate[k]);
    out << format_stamp(e.aligned.estimate[k].stamp_ns) << line;
  }
  if (!out.flush()) throw std::runtime_error("write failed on --pairs-out " + path);
}

double number(const cli::Args& args, const std::string& name, double fallback) {
  if (!args.has(name)) return fallback;
  const std::string text = args.get(name);
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument("--" + name + " '" + text + "' is not a number");
  return value;
}

int run(const cli::Args& args) {
  EvaluationOptions options;
  options.max_diff_s = number(args, "max-diff", options.max_diff_s);
  options.alignment = parse_alignment(args.get("align", alignment_name(options.alignment)));
  options.delta = number(args, "delta", options.delta);
  options.delta_unit =
      parse_delta_unit(args.get("delta-unit", delta_unit_name(options.delta_unit)));
  const Trajectory reference = read_tum(args.require("ref"));
  const Trajectory estimate = read_tum(args.require("est"));
  const TrajectoryEvaluation e = evaluate_trajectory(reference, estimate, options);
  const Similarity& a = e.alignment;
  std::printf("%zu pairs: %zu estimate and %zu reference poses, stamps at most %g s apart\n",
              e.ate.size(), estimate.size(), reference.size(), options.max_diff_s);
  std::printf("alignment %s: rotation %.4f deg, translation (%.4f %.4f %.4f) m, scale %.6f\n",
              alignment_name(options.alignment),
              Eigen::AngleAxisd(a.rotation).angle() * 180.0 / 3.14159265358979323846,
              a.translation.x(), a.translation.y(), a.translation.z(), a.scale);
  print_stats("ATE", e.ate_stats);
  std::printf("RPE over %g %s:\n", options.delta, delta_unit_name(options.delta_unit));
  print_stats("RPE", e.rpe_stats);
  if (args.has("pairs-out")) write_pairs(args.get("pairs-out"), e);
  cli::JsonObject out;
  out.add("pairs", e.ate.size()).add("reference_poses", reference.size());
  out.add("estimate_poses", estimate.size()).add("max_diff", options.max_diff_s);
  out.add("alignment", alignment_name(options.alignment)).add("scale", a.scale);
  out.add("delta", options.delta).add("delta_unit", delta_unit_name(options.delta_unit));
  out.add("ate", stats_json(e.ate_stats)).add("rpe", stats_json(e.rpe_stats));
  std::printf("%s\n", out.str().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_tool("evaluate_trajectory", [&] {
    const cli::Args args(argc, argv, {});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only({"ref", "est", "max-diff", "align", "delta", "delta-unit", "pairs-out"});
    if (!args.positional().empty())
      throw std::invalid_argument("unexpected argument '" + args.positional().front() + "'");
    return run(args);
  });
}
