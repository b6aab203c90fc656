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

const char* const kDescription =
    "  Pairs each pose of the shorter trajectory with the nearest stamp of the other within\n"
    "  --max-diff seconds (default 0.01), aligns the estimate onto the reference by least squares\n"
    "  (Umeyama; default se3, sim3 also fits a scale), then reports the ATE (distance between\n"
    "  paired positions) and the RPE (translation of (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) over steps of\n"
    "  --delta frames, metres travelled or seconds; default 1 frame). Figures equal evo's\n"
    "  `evo_ape -a` (-as for sim3) and `evo_rpe --delta N --delta_unit f|m`. --pairs-out writes\n"
    "  one line per pair: 't ref_x ref_y ref_z est_x est_y est_z ate' (aligned, m).\n"
    "  The last line is one JSON object.";

struct Options {
  std::string ref, est, align, delta_unit, pairs_out;
  EvaluationOptions evaluation;
};

cli::Json stats_json(const ErrorStats& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"count", s.count}};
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

int run(Options& o) {
  EvaluationOptions& options = o.evaluation;
  options.alignment = parse_alignment(o.align);
  options.delta_unit = parse_delta_unit(o.delta_unit);
  const Trajectory reference = read_tum(o.ref);
  const Trajectory estimate = read_tum(o.est);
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
  if (!o.pairs_out.empty()) write_pairs(o.pairs_out, e);
  cli::print_line({{"pairs", e.ate.size()},
                   {"reference_poses", reference.size()},
                   {"estimate_poses", estimate.size()},
                   {"max_diff", options.max_diff_s},
                   {"alignment", alignment_name(options.alignment)},
                   {"scale", a.scale},
                   {"delta", options.delta},
                   {"delta_unit", delta_unit_name(options.delta_unit)},
                   {"ate", stats_json(e.ate_stats)},
                   {"rpe", stats_json(e.rpe_stats)}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "evaluate_trajectory");
  Options o;
  o.align = alignment_name(o.evaluation.alignment);
  o.delta_unit = delta_unit_name(o.evaluation.delta_unit);
  app.add_option("--ref", o.ref, "reference (ground truth) TUM file")->required();
  app.add_option("--est", o.est, "estimated TUM file")->required();
  cli::number(app, "--max-diff", o.evaluation.max_diff_s, "s, largest stamp difference of a pair");
  app.add_option("--align", o.align, "se3, sim3 or none")->capture_default_str();
  cli::number(app, "--delta", o.evaluation.delta, "RPE step, in --delta-unit");
  app.add_option("--delta-unit", o.delta_unit, "frames, m or s")->capture_default_str();
  app.add_option("--pairs-out", o.pairs_out, "one line per pair (aligned positions, ATE)");
  return cli::run_tool(app, argc, argv, [&] { return run(o); });
}
