#pragma once
// Particle weights and resampling: effective sample size (Liu 1996; the adaptive
// resampling criterion of Grisetti et al. 2007) and low-variance (systematic)
// resampling (Thrun, Burgard & Fox, "Probabilistic Robotics", 4.3).

#include <cstddef>
#include <vector>

namespace sensornet::slam {

// Normalises log-weights in place to weights summing to 1 (returned).
std::vector<double> normalise_log_weights(const std::vector<double>& log_weights);

// 1 / sum(w^2) of normalised weights: N for uniform weights, 1 for a single survivor.
double effective_sample_size(const std::vector<double>& weights);

// Indices of the particles that survive, N draws with one random offset `u` in
// [0, 1/N): a particle of weight w is copied floor(wN) or ceil(wN) times.
std::vector<std::size_t> low_variance_resample(const std::vector<double>& weights, double u);

}  // namespace sensornet::slam
