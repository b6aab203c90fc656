// The SMC sampler over frames (docs/model.md section 4): particles aged and sampled in parallel,
// each with its own generator seeded from the caller's, weights in log space, systematic resampling
// when the ESS falls under ess_fraction * L, the best particle's clusters as the output.
#include "signature_slam/sampler/sampler.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numeric>

#include "sampler/internal.hpp"

namespace signature_slam {

using detail::Cluster;
using detail::Particle;

namespace {

double log_sum_exp(const std::vector<double>& v) {
  const double top = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += std::exp(x - top);
  return top + std::log(sum);
}

ClusterSummary summarise(const Cluster& cl, const Particle& p, const detail::Frame& frame,
                         const ClusterPrior& prior, std::size_t slot) {
  ClusterSummary out;
  out.id = cl.id;
  ClusterStats own(frame.colour_bins);
  for (std::size_t i = 0; i < p.assignment.size(); ++i) {
    if (p.assignment[i] != static_cast<int>(slot)) continue;
    out.point_indices.push_back(static_cast<std::uint32_t>(i));
    own.add(Eigen::Vector3d(frame.position(i)), frame.colour(i), frame.angles[i]);
  }
  out.n_points = out.point_indices.size();
  out.stats = own.to_sufficient();
  const ClusterPosterior post = posterior(prior, cl.stats);
  out.mu = post.mu;
  out.sigma = post.expected_sigma();
  if (frame.colour_bins > 0) out.colour_probs = post.expected_delta();
  out.lambda = post.expected_lambda();
  return out;
}

}  // namespace

struct SmcSampler::Impl {
  SamplerConfig config;
  ClusterPrior prior;
  std::vector<Particle> particles;
  PredictiveTables tables;
  detail::Frame frame;
  std::uint64_t frame_number = 0;  // frames seen, this one included

  void run_particles(const Observations& obs, Rng& rng);
  void number_new_clusters();
  void weigh(SamplerDiagnostics& diag, bool has_points);
  void resample(Rng& rng);
};

void SmcSampler::Impl::run_particles(const Observations& obs, Rng& rng) {
  const int colour_bins = frame.colour_bins;
  const int colour_k = obs.has_colour() ? obs.colour_k : 0;
  std::vector<std::uint64_t> seeds(particles.size());
  for (auto& seed : seeds) seed = rng();
  std::vector<std::exception_ptr> errors(particles.size());
  const auto count = static_cast<long>(particles.size());
#pragma omp parallel for num_threads(config.threads) schedule(static)
  for (long l = 0; l < count; ++l) {
    const auto u = static_cast<std::size_t>(l);
    try {
      Rng local(seeds[u]);
      age_particle(particles[u], config, prior, colour_bins, colour_k, local);
      if (frame.n_points > 0) sample_frame(particles[u], frame, config, prior, local);
    } catch (...) {
      errors[u] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// A cluster born in frame t is numbered (t << 32) + the lowest index of its points in that frame:
// unique within a particle (its points are disjoint from the other clusters'), never reused by a
// later frame, independent of thread scheduling, and the same in every particle that grouped the
// object alike, so that the output keeps its ids when the best particle changes.
void SmcSampler::Impl::number_new_clusters() {
  const std::uint64_t birth = frame_number << 32;
  for (Particle& p : particles) {
    std::vector<std::uint64_t> lowest(p.clusters.size(), 0);
    std::vector<bool> found(p.clusters.size(), false);
    for (std::size_t i = 0; i < p.assignment.size(); ++i) {
      const auto k = static_cast<std::size_t>(p.assignment[i]);
      if (!found[k]) lowest[k] = i;
      found[k] = true;
    }
    for (std::size_t k = 0; k < p.clusters.size(); ++k)
      if (p.clusters[k].id == 0) p.clusters[k].id = birth + lowest[k];
  }
}

void SmcSampler::Impl::weigh(SamplerDiagnostics& diag, bool has_points) {
  std::vector<double> lw(particles.size());
  std::vector<double> inc(particles.size());
  for (std::size_t l = 0; l < particles.size(); ++l) {
    inc[l] = particles[l].log_weight + (has_points ? particles[l].increment : 0.0);
    diag.evaluations += has_points ? particles[l].evaluations : 0;
  }
  // Previous weights are normalised, so log sum_l w_{t-1} w_t estimates log p(x_t | past).
  const double norm = log_sum_exp(inc);
  diag.log_evidence = has_points ? norm : 0.0;
  double sum_sq = 0.0;
  for (std::size_t l = 0; l < particles.size(); ++l) {
    lw[l] = inc[l] - norm;
    particles[l].log_weight = lw[l];
    sum_sq += std::exp(2.0 * lw[l]);
  }
  diag.ess = std::clamp(1.0 / sum_sq, 1.0, static_cast<double>(particles.size()));
  diag.best_particle =
      static_cast<std::size_t>(std::max_element(lw.begin(), lw.end()) - lw.begin());
  diag.log_weights = lw;
  diag.clusters_alive = particles[diag.best_particle].clusters.size();
}

std::vector<std::size_t> detail::systematic_picks(const std::vector<double>& log_weights,
                                                  double u) {
  const std::size_t count = log_weights.size();
  const double step = 1.0 / static_cast<double>(count);
  std::vector<std::size_t> picks;
  picks.reserve(count);
  double cumulative = std::exp(log_weights[0]);
  std::size_t j = 0;
  for (std::size_t l = 0; l < count; ++l, u += step) {
    while (u > cumulative && j + 1 < count) cumulative += std::exp(log_weights[++j]);
    picks.push_back(j);
  }
  return picks;
}

// Systematic resampling: one uniform, L evenly spaced pointers into the cumulative weights.
void SmcSampler::Impl::resample(Rng& rng) {
  const std::size_t count = particles.size();
  const double u =
      std::uniform_real_distribution<double>(0.0, 1.0 / static_cast<double>(count))(rng);
  std::vector<double> log_weights(count);
  for (std::size_t l = 0; l < count; ++l) log_weights[l] = particles[l].log_weight;
  std::vector<Particle> next;
  next.reserve(count);
  for (const std::size_t j : detail::systematic_picks(log_weights, u)) next.push_back(particles[j]);
  for (Particle& p : next) p.log_weight = -std::log(static_cast<double>(count));
  particles = std::move(next);
}

SmcSampler::SmcSampler(Validated<SamplerConfig> config) : impl_(std::make_unique<Impl>()) {
  impl_->config = *config;
  impl_->prior = config->prior;
  impl_->particles.resize(static_cast<std::size_t>(config->L));
  for (Particle& p : impl_->particles) p.log_weight = -std::log(static_cast<double>(config->L));
}

SmcSampler::~SmcSampler() = default;
SmcSampler::SmcSampler(SmcSampler&&) noexcept = default;
SmcSampler& SmcSampler::operator=(SmcSampler&&) noexcept = default;

const SamplerConfig& SmcSampler::config() const {
  return impl_->config;
}

FrameResult SmcSampler::step(const Observations& obs, Rng& rng) {
  detail::check_observations(obs);
  Impl& m = *impl_;
  ++m.frame_number;
  detail::prepare_frame(obs, m.config, m.tables, m.frame);
  m.run_particles(obs, rng);
  m.number_new_clusters();
  FrameResult result;
  const bool has_points = obs.size() > 0;
  m.weigh(result.diag, has_points);
  const Particle& best = m.particles[result.diag.best_particle];
  for (std::size_t k = 0; has_points && k < best.clusters.size(); ++k) {
    if (best.clusters[k].n_frame > 0)
      result.clusters.push_back(summarise(best.clusters[k], best, m.frame, m.prior, k));
  }
  result.diag.resampled = has_points && result.diag.ess < m.config.ess_fraction * m.config.L;
  if (result.diag.resampled) m.resample(rng);
  return result;
}

}  // namespace signature_slam
