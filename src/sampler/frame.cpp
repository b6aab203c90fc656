// Checking a frame's observations and preparing what every particle reads from them.
#include <cmath>
#include <stdexcept>
#include <string>

#include "sampler/internal.hpp"

namespace signature_slam::detail {

namespace {

constexpr double kMaxCoordinate = 1e4;  // m
constexpr double kMaxAngle = 1e6;       // angle sums stay finite
constexpr int kMaxColourK = 1000;       // counts per colour signature
constexpr std::uint32_t kNone = 0xffffffffu;

struct Refuse {
  const char* caller;
  void operator()(bool ok, const std::string& what) const {
    if (!ok) throw std::invalid_argument(std::string(caller) + ": observations: " + what);
  }
};

void check_colour(const Observations& obs, const Refuse& refuse) {
  const auto n = static_cast<Eigen::Index>(obs.size());
  refuse(obs.colour_counts.rows() == n, "colour_counts has " +
                                            std::to_string(obs.colour_counts.rows()) +
                                            " rows for " + std::to_string(n) + " points");
  refuse(obs.colour_k > 0, "colour_k must be > 0 when colour_counts is given");
  refuse(obs.colour_k <= kMaxColourK, "colour_k must be <= 1000 (lgamma tables grow with it)");
  for (Eigen::Index i = 0; i < n; ++i) {
    refuse(obs.colour_counts.row(i).minCoeff() >= 0,
           "negative colour count at point " + std::to_string(i));
    refuse(obs.colour_counts.row(i).sum() == obs.colour_k,
           "colour counts of point " + std::to_string(i) +
               " do not sum to colour_k = " + std::to_string(obs.colour_k));
  }
}

// The units of assignment: the points of each segment (all points alone without segments), in
// the order of their first points, with their statistics and new-cluster terms.
void prepare_units(const Observations& obs, const SamplerConfig& config, PredictiveTables& tables,
                   Frame& frame) {
  const std::size_t n = frame.n_points;
  std::vector<std::uint32_t> unit_of_segment(obs.segment.empty() ? 0 : n, kNone);
  std::vector<std::uint32_t> unit_of_point(n);
  std::vector<std::uint32_t> sizes;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t& unit = obs.segment.empty()
                              ? unit_of_point[i]
                              : unit_of_segment[static_cast<std::size_t>(obs.segment[i])];
    if (obs.segment.empty() || unit == kNone) {
      unit = static_cast<std::uint32_t>(sizes.size());
      sizes.push_back(0);
    }
    unit_of_point[i] = unit;
    ++sizes[unit];
  }
  frame.n_units = sizes.size();
  frame.unit_begin.assign(frame.n_units + 1, 0);
  for (std::size_t u = 0; u < frame.n_units; ++u)
    frame.unit_begin[u + 1] = frame.unit_begin[u] + sizes[u];
  frame.unit_points.resize(n);
  std::vector<std::uint32_t> next(frame.unit_begin.begin(), frame.unit_begin.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    frame.unit_points[next[unit_of_point[i]]++] = static_cast<std::uint32_t>(i);
  frame.unit_stats.assign(frame.n_units, ClusterStats(frame.colour_bins));
  frame.unit_log_coef.assign(frame.n_units, 0.0);
  frame.unit_log_new.resize(frame.n_units);
  bool blocks = false;
  for (std::size_t u = 0; u < frame.n_units; ++u) {
    for (std::uint32_t r = frame.unit_begin[u]; r < frame.unit_begin[u + 1]; ++r) {
      const std::uint32_t i = frame.unit_points[r];
      frame.unit_stats[u].add(Eigen::Vector3d(frame.position(i)), frame.colour(i), frame.angles[i]);
      frame.unit_log_coef[u] += frame.log_coef[i];
    }
    blocks = blocks || frame.unit_size(u) > 1;
  }
  if (blocks)
    tables.reserve_marginal_norms(config.prior, static_cast<std::size_t>(config.M) + n + 1);
  const double log_alpha = std::log(config.alpha);
  const ClusterPrior& prior = config.prior;
  for (std::size_t u = 0; u < frame.n_units; ++u) {
    const std::uint32_t b = frame.unit_size(u);
    frame.unit_log_new[u] = b == 1 ? frame.log_new[frame.first_point(u)]
                                   : log_alpha + std::lgamma(static_cast<double>(b)) +
                                         log_marginal(prior, frame.unit_stats[u], tables);
  }
}

}  // namespace

void check_observations(const Observations& obs, const char* caller) {
  const Refuse refuse{caller};
  const auto n = static_cast<Eigen::Index>(obs.size());
  refuse(obs.positions.allFinite(), "positions contain NaN or infinite values");
  // Squared Mahalanobis distances of points 1e4 m away stay far from overflow.
  refuse(n == 0 || obs.positions.cwiseAbs().maxCoeff() <= kMaxCoordinate,
         "positions must be within 10 km of the map origin");
  refuse(obs.angles.size() == n, "angles has " + std::to_string(obs.angles.size()) +
                                     " entries for " + std::to_string(n) + " points");
  refuse(obs.angles.allFinite(), "angles contain NaN or infinite values");
  refuse(n == 0 || obs.angles.minCoeff() >= 0.0, "angles must be >= 0");
  refuse(n == 0 || obs.angles.maxCoeff() <= kMaxAngle, "angles must be <= 1e6");
  if (obs.has_colour()) check_colour(obs, refuse);
  refuse(obs.segment.empty() || obs.segment.size() == obs.size(),
         "segment has " + std::to_string(obs.segment.size()) + " entries for " + std::to_string(n) +
             " points");
  for (std::size_t i = 0; i < obs.segment.size(); ++i) {
    refuse(obs.segment[i] >= 0 && static_cast<std::size_t>(obs.segment[i]) < obs.size(),
           "segment of point " + std::to_string(i) + " must be in [0, " + std::to_string(n) + ")");
  }
}

void prepare_frame(const Observations& obs, const SamplerConfig& config, PredictiveTables& tables,
                   Frame& frame) {
  frame.n_points = obs.size();
  frame.positions = obs.positions.data();
  frame.angles = obs.angles.data();
  frame.colour_bins = obs.has_colour() ? obs.colour_bins() : 0;
  frame.tables = &tables;
  tables.colour_k = frame.colour_bins > 0 ? obs.colour_k : 0;
  tables.reserve_t_norms(config.prior.nu0, static_cast<std::size_t>(config.M) + frame.n_points + 1);
  frame.offsets.assign(frame.n_points + 1, 0);
  frame.bins.clear();
  frame.counts.clear();
  frame.log_coef.assign(frame.n_points, 0.0);
  if (frame.colour_bins > 0) {
    const double v_q0 = config.prior.q0 * frame.colour_bins;
    if (tables.total.offset() != v_q0 || tables.per_bin.offset() != config.prior.q0) {
      tables.total = LgammaTable(v_q0);
      tables.per_bin = LgammaTable(config.prior.q0);
    }
    // Largest count a cluster can hold: M auxiliary points and every point of the frame.
    const auto top = (static_cast<std::size_t>(config.M) + frame.n_points + 1) *
                         static_cast<std::size_t>(obs.colour_k) +
                     1;
    tables.total.reserve(top);
    tables.per_bin.reserve(top);
    const double log_k_fact = std::lgamma(obs.colour_k + 1.0);
    for (std::size_t i = 0; i < frame.n_points; ++i) {
      double coef = log_k_fact;
      for (int j = 0; j < frame.colour_bins; ++j) {
        const std::int32_t c = obs.colour_counts(static_cast<Eigen::Index>(i), j);
        if (c == 0) continue;
        frame.bins.push_back(j);
        frame.counts.push_back(c);
        coef -= std::lgamma(c + 1.0);
      }
      frame.log_coef[i] = coef;
      frame.offsets[i + 1] = frame.bins.size();
    }
  }
  // The new-cluster term alpha p(x | G0): the predictive of empty statistics.
  const ClusterStats empty(frame.colour_bins);
  PredictiveCache prior_cache;
  prior_cache.update(config.prior, empty, tables);
  frame.log_new.resize(frame.n_points);
  const double log_alpha = std::log(config.alpha);
  for (std::size_t i = 0; i < frame.n_points; ++i) {
    frame.log_new[i] =
        log_alpha + prior_cache.log_predictive(frame.position(i), frame.colour(i), frame.angles[i],
                                               empty.colour(), tables);
  }
  prepare_units(obs, config, tables, frame);
}

}  // namespace signature_slam::detail
