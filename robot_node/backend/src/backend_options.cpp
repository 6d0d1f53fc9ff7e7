// BackendOptions::validate: every field in its range, the first bad one named.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sensornet/backend/submap_backend.hpp"

namespace sensornet::backend {
namespace {

template <typename T>
void check(bool ok, const char* field, const char* rule, T value) {
  if (ok) return;
  std::ostringstream s;
  s << "BackendOptions." << field << " " << rule << " (got " << value << ")";
  throw std::invalid_argument(s.str());
}

void positive(double v, const char* field) {
  check(std::isfinite(v) && v > 0.0, field, "must be finite and > 0", v);
}
void non_negative(double v, const char* field) {
  check(std::isfinite(v) && v >= 0.0, field, "must be finite and >= 0", v);
}

}  // namespace

void BackendOptions::validate() const {
  positive(resolution, "resolution");
  check(max_range > resolution && std::isfinite(max_range), "max_range",
        "must be finite and > resolution", max_range);
  positive(submap_travel, "submap_travel");
  non_negative(rotation_travel_radius, "rotation_travel_radius");
  non_negative(node_travel, "node_travel");
  positive(local_max_correction, "local_max_correction");
  positive(local_max_rotation, "local_max_rotation");
  check(local_min_inlier_fraction >= 0.0 && local_min_inlier_fraction <= 1.0,
        "local_min_inlier_fraction", "must be in [0, 1]", local_min_inlier_fraction);
  positive(local_max_rms, "local_max_rms");
  check(
      std::isfinite(local_heading_slip) && local_heading_slip >= 0.0 && local_heading_slip <= 100.0,
      "local_heading_slip", "must be in [0, 100]", local_heading_slip);
  check(std::isfinite(points_per_independent) && points_per_independent >= 1.0,
        "points_per_independent", "must be finite and >= 1", points_per_independent);
  positive(min_translation_sigma, "min_translation_sigma");
  positive(min_rotation_sigma, "min_rotation_sigma");
  positive(motion_min_sigma, "motion_min_sigma");
  non_negative(motion_sigma_per_metre, "motion_sigma_per_metre");
  non_negative(motion_sigma_per_radian, "motion_sigma_per_radian");
  positive(closure_search_travel, "closure_search_travel");
  non_negative(window_xy_base, "window_xy_base");
  non_negative(window_xy_per_metre, "window_xy_per_metre");
  check(std::isfinite(window_xy_max) && window_xy_max >= window_xy_base, "window_xy_max",
        "must be finite and >= window_xy_base", window_xy_max);
  non_negative(window_theta_base, "window_theta_base");
  non_negative(window_theta_per_metre, "window_theta_per_metre");
  check(std::isfinite(window_theta_max) && window_theta_max >= window_theta_base,
        "window_theta_max", "must be finite and >= window_theta_base", window_theta_max);
  non_negative(closure_reach, "closure_reach");
  check(closure_max_submaps_per_scan >= 1, "closure_max_submaps_per_scan", "must be >= 1",
        closure_max_submaps_per_scan);
  check(closure_min_score > 0.0 && closure_min_score <= 1.0, "closure_min_score",
        "must be in (0, 1]", closure_min_score);
  check(closure_max_second_ratio > 0.0 && closure_max_second_ratio <= 1.0,
        "closure_max_second_ratio", "must be in (0, 1]", closure_max_second_ratio);
  positive(closure_loss_scale, "closure_loss_scale");
  check(std::isfinite(closure_sigma_factor) && closure_sigma_factor >= 1.0, "closure_sigma_factor",
        "must be finite and >= 1", closure_sigma_factor);
  check(!gnc_scale_factors.empty() && gnc_scale_factors.back() == 1.0, "gnc_scale_factors",
        "must end with 1", gnc_scale_factors.empty() ? 0.0 : gnc_scale_factors.back());
  for (std::size_t i = 0; i < gnc_scale_factors.size(); ++i) {
    const double f = gnc_scale_factors[i];
    check(std::isfinite(f) && f >= 1.0, "gnc_scale_factors", "must be finite and >= 1", f);
    check(i == 0 || f < gnc_scale_factors[i - 1], "gnc_scale_factors", "must be decreasing", f);
  }
  check(outlier_strikes >= 0, "outlier_strikes", "must be >= 0", outlier_strikes);
  check(optimize_every_closures >= 1, "optimize_every_closures", "must be >= 1",
        optimize_every_closures);
  non_negative(optimize_every_travel, "optimize_every_travel");
  check(optimizer_iterations >= 1, "optimizer_iterations", "must be >= 1", optimizer_iterations);
  check(final_optimizer_iterations >= 1, "final_optimizer_iterations", "must be >= 1",
        final_optimizer_iterations);
  check(final_outlier_rounds >= 0, "final_outlier_rounds", "must be >= 0", final_outlier_rounds);
  check(search_min_score > 0.0 && search_min_score <= closure_min_score, "search_min_score",
        "must be in (0, closure_min_score]", search_min_score);
  check(search_partitions >= 1 && search_partitions <= 256, "search_partitions",
        "must be in [1, 256]", search_partitions);
  check(search_threads >= 1 && search_threads <= 256, "search_threads", "must be in [1, 256]",
        search_threads);
  check(search_cache_mb >= 0.0 && search_cache_mb <= 1e6, "search_cache_mb", "must be in [0, 1e6]",
        search_cache_mb);
}

}  // namespace sensornet::backend
