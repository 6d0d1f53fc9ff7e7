#include "sensornet/slam/resampling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sensornet::slam {

std::vector<double> normalise_log_weights(const std::vector<double>& log_weights) {
  if (log_weights.empty()) return {};
  const double max = *std::max_element(log_weights.begin(), log_weights.end());
  std::vector<double> w(log_weights.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) sum += (w[i] = std::exp(log_weights[i] - max));
  for (auto& x : w) x /= sum;
  return w;
}

double effective_sample_size(const std::vector<double>& weights) {
  double sq = 0.0;
  for (double w : weights) sq += w * w;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights, double u) {
  const std::size_t n = weights.size();
  if (n == 0) return {};
  const double step = 1.0 / static_cast<double>(n);
  if (!(u >= 0.0 && u < step))
    throw std::invalid_argument("low_variance_resample: u must be in [0, 1/N)");
  std::vector<std::size_t> out;
  out.reserve(n);
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const double target = u + static_cast<double>(m) * step;
    while (target > cumulative && i + 1 < n) cumulative += weights[++i];
    out.push_back(i);
  }
  return out;
}

}  // namespace sensornet::slam
