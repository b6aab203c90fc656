// Contingency-table scores of a clustering against ground truth.
#include "signature_slam/eval/clustering_metrics.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace signature_slam {

namespace {

double pairs(double n) {
  return 0.5 * n * (n - 1.0);
}

// Entropy (nats) of the distribution given by counts summing to `total`.
double entropy(const std::map<std::int64_t, double>& counts, double total) {
  double h = 0.0;
  for (const auto& [label, c] : counts) h -= c / total * std::log(c / total);
  return h;
}

}  // namespace

ClusteringScores clustering_scores(const std::vector<std::int64_t>& truth,
                                   const std::vector<std::int64_t>& predicted) {
  if (truth.size() != predicted.size())
    throw std::invalid_argument("clustering_scores: truth has " + std::to_string(truth.size()) +
                                " labels, predicted " + std::to_string(predicted.size()));
  if (truth.empty()) throw std::invalid_argument("clustering_scores: no points");
  std::map<std::pair<std::int64_t, std::int64_t>, double> joint;
  std::map<std::int64_t, double> rows;
  std::map<std::int64_t, double> cols;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    joint[{truth[i], predicted[i]}] += 1.0;
    rows[truth[i]] += 1.0;
    cols[predicted[i]] += 1.0;
  }
  const auto n = static_cast<double>(truth.size());
  double index = 0.0;
  double mutual = 0.0;
  for (const auto& [key, c] : joint) {
    index += pairs(c);
    mutual += c / n * std::log(c * n / (rows[key.first] * cols[key.second]));
  }
  double sum_rows = 0.0;
  double sum_cols = 0.0;
  for (const auto& [label, c] : rows) sum_rows += pairs(c);
  for (const auto& [label, c] : cols) sum_cols += pairs(c);
  const double expected = n > 1.0 ? sum_rows * sum_cols / pairs(n) : 0.0;
  const double maximum = 0.5 * (sum_rows + sum_cols);
  ClusteringScores out;
  out.ari = maximum == expected ? 1.0 : (index - expected) / (maximum - expected);
  const double h_truth = entropy(rows, n);
  const double h_pred = entropy(cols, n);
  out.homogeneity = h_truth == 0.0 ? 1.0 : mutual / h_truth;
  out.completeness = h_pred == 0.0 ? 1.0 : mutual / h_pred;
  return out;
}

}  // namespace signature_slam
