#include "sensornet/fusion/field_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sensornet::fusion {

void FieldRefinementOptions::validate() const {
  if (!(node_spacing > 0.0))
    throw std::invalid_argument("FieldRefinementOptions.node_spacing: must be > 0");
  if (!(sigma > 0.0)) throw std::invalid_argument("FieldRefinementOptions.sigma: must be > 0");
  if (stride < 1) throw std::invalid_argument("FieldRefinementOptions.stride: must be >= 1");
  for (const Stage& s : stages) {
    if (!(s.step_xy > 0.0) || !(s.step_theta > 0.0) || s.half < 0)
      throw std::invalid_argument("FieldRefinementOptions.stages: steps must be > 0, half >= 0");
  }
}

LikelihoodField::LikelihoodField(const std::vector<Point2D>& walls,
                                 const FieldRefinementOptions& options) {
  options.validate();
  if (walls.empty()) return;
  spacing_ = options.node_spacing;
  inv_ = 1.0 / spacing_;
  const double reach = 3.0 * options.sigma;
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  for (const Point2D& p : walls) {
    min_x = std::min(min_x, p.x);
    min_y = std::min(min_y, p.y);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  }
  origin_ = {min_x - reach - spacing_, min_y - reach - spacing_};
  width_ = static_cast<long>(std::ceil((max_x - min_x + 2 * reach) * inv_)) + 3;
  height_ = static_cast<long>(std::ceil((max_y - min_y + 2 * reach) * inv_)) + 3;
  values_.assign(static_cast<std::size_t>(width_ * height_), 0.0F);
  const long r = static_cast<long>(std::ceil(reach * inv_));
  const double k = -0.5 / (options.sigma * options.sigma);
  for (const Point2D& p : walls) {
    const double gx = (p.x - origin_.x) * inv_, gy = (p.y - origin_.y) * inv_;
    const long cx = static_cast<long>(std::lround(gx)), cy = static_cast<long>(std::lround(gy));
    for (long y = std::max(0L, cy - r); y <= std::min(height_ - 1, cy + r); ++y) {
      for (long x = std::max(0L, cx - r); x <= std::min(width_ - 1, cx + r); ++x) {
        const double dx = (static_cast<double>(x) - gx) * spacing_;
        const double dy = (static_cast<double>(y) - gy) * spacing_;
        const float v = static_cast<float>(std::exp(k * (dx * dx + dy * dy)));
        float& cell = values_[static_cast<std::size_t>(y * width_ + x)];
        cell = std::max(cell, v);
      }
    }
  }
}

double LikelihoodField::at(double x, double y) const {
  const double gx = (x - origin_.x) * inv_, gy = (y - origin_.y) * inv_;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const long ix = static_cast<long>(fx), iy = static_cast<long>(fy);
  if (ix < 0 || iy < 0 || ix + 1 >= width_ || iy + 1 >= height_) return 0.0;
  const double ax = gx - fx, ay = gy - fy;
  const float* row = &values_[static_cast<std::size_t>(iy * width_ + ix)];
  const double v00 = static_cast<double>(row[0]), v10 = static_cast<double>(row[1]);
  const double v01 = static_cast<double>(row[width_]), v11 = static_cast<double>(row[width_ + 1]);
  return (1 - ay) * ((1 - ax) * v00 + ax * v10) + ay * ((1 - ax) * v01 + ax * v11);
}

double LikelihoodField::score(const std::vector<Point2D>& points, const Pose2D& pose) const {
  if (points.empty() || empty()) return 0.0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  double sum = 0.0;
  for (const Point2D& p : points) sum += at(pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y);
  return sum / static_cast<double>(points.size());
}

FieldRefinement refine_on_field(const LikelihoodField& field,
                                const std::vector<Point2D>& all_points, const Pose2D& start,
                                const FieldRefinementOptions& options) {
  std::vector<Point2D> points;
  for (std::size_t i = 0; i < all_points.size(); i += static_cast<std::size_t>(options.stride))
    points.push_back(all_points[i]);
  FieldRefinement best{start, field.score(points, start)};
  for (const FieldRefinementOptions::Stage& stage : options.stages) {
    const Pose2D centre = best.pose;
    for (int it = -stage.half; it <= stage.half; ++it) {
      const double theta = centre.theta + it * stage.step_theta;
      for (int iy = -stage.half; iy <= stage.half; ++iy) {
        for (int ix = -stage.half; ix <= stage.half; ++ix) {
          const Pose2D p{centre.x + ix * stage.step_xy, centre.y + iy * stage.step_xy, theta};
          const double v = field.score(points, p);
          if (v > best.score) best = {p, v};
        }
      }
    }
  }
  return best;
}

}  // namespace sensornet::fusion
