#include "sensornet/sim/walker.hpp"

#include <cmath>
#include <stdexcept>

namespace sensornet::sim {

namespace {
double dist(const Point2D& a, const Point2D& b) { return std::hypot(b.x - a.x, b.y - a.y); }
}  // namespace

void Walker::validate() const {
  if (path.empty()) throw std::invalid_argument("Walker.path: needs at least one point");
  for (const Point2D& p : path) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("Walker.path: points must be finite");
    }
  }
  if (!std::isfinite(speed) || speed < 0.0) {
    throw std::invalid_argument("Walker.speed: must be finite and >= 0");
  }
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw std::invalid_argument("Walker.radius: must be finite and > 0");
  }
  if (!std::isfinite(start_time)) throw std::invalid_argument("Walker.start_time: not finite");
}

Point2D Walker::position_at(double t) const {
  if (path.empty()) return {};
  const std::size_t n = path.size();
  const bool loop = mode == Mode::kLoop;
  const std::size_t segments = loop ? n : n - 1;
  double length = 0.0;
  for (std::size_t i = 0; i < segments; ++i) length += dist(path[i], path[(i + 1) % n]);
  if (length <= 0.0 || speed <= 0.0) return path.front();

  double s = speed * (t - start_time);
  if (loop) {
    s = std::fmod(s, length);
    if (s < 0.0) s += length;
  } else {
    s = std::fmod(s, 2.0 * length);
    if (s < 0.0) s += 2.0 * length;
    if (s > length) s = 2.0 * length - s;
  }
  for (std::size_t i = 0; i < segments; ++i) {
    const Point2D& a = path[i];
    const Point2D& b = path[(i + 1) % n];
    const double l = dist(a, b);
    if (s <= l && l > 0.0) {
      const double f = s / l;
      return Point2D{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
    }
    s -= l;
  }
  return loop ? path.front() : path.back();
}

std::optional<double> Walker::intersect(const Point2D& origin, const Point2D& direction,
                                        double t) const {
  const Point2D c = position_at(t);
  const double fx = origin.x - c.x;
  const double fy = origin.y - c.y;
  const double b = fx * direction.x + fy * direction.y;
  const double cc = fx * fx + fy * fy - radius * radius;
  if (cc <= 0.0) return 0.0;  // origin inside the walker
  const double disc = b * b - cc;
  if (disc < 0.0) return std::nullopt;
  const double near = -b - std::sqrt(disc);
  if (near < 0.0) return std::nullopt;  // circle behind the origin
  return near;
}

}  // namespace sensornet::sim
