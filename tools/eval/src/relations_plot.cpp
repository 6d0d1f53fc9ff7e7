#include "sensornet/eval/relations_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "sensornet/io/atomic_file.hpp"

namespace sensornet::eval {

Bgr error_colour(double error, const RelationsPlotOptions& options) {
  const double t = std::clamp(std::log(std::max(error, 1e-12) / options.error_low) /
                                  std::log(options.error_high / options.error_low),
                              0.0, 1.0);
  // Green (0, 190, 0) -> yellow (0, 210, 250) -> red (0, 0, 230): the halves interpolated.
  const auto mix = [](double a, double b, double f) {
    return static_cast<unsigned char>(std::lround(a + (b - a) * f));
  };
  if (t < 0.5) return {0, mix(190, 210, 2.0 * t), mix(0, 250, 2.0 * t)};
  return {0, mix(210, 0, 2.0 * t - 1.0), mix(250, 230, 2.0 * t - 1.0)};
}

void write_relations_plot(const Trajectory& trajectory, const RelationsEvaluation& evaluation,
                          const std::filesystem::path& png, const RelationsPlotOptions& options) {
  if (!(options.metres_per_pixel > 0.0) || options.margin_px < 0 || !(options.error_low > 0.0) ||
      !(options.error_high > options.error_low)) {
    throw std::invalid_argument(
        "relations plot: metres_per_pixel and error_low must be > 0, "
        "margin_px >= 0, error_high > error_low");
  }
  if (trajectory.poses.empty()) throw std::invalid_argument("relations plot: empty trajectory");
  double min_x = trajectory.poses.front().x, max_x = min_x;
  double min_y = trajectory.poses.front().y, max_y = min_y;
  for (const auto& p : trajectory.poses) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const double span = std::max(max_x - min_x, max_y - min_y) / options.metres_per_pixel;
  if (!(span < 20000.0)) {
    throw std::invalid_argument(
        fmt::format("relations plot: the path spans {:.0f} m, more than 20000 pixels at {} m "
                    "per pixel",
                    span * options.metres_per_pixel, options.metres_per_pixel));
  }
  const int m = options.margin_px;
  const int width = static_cast<int>(std::ceil((max_x - min_x) / options.metres_per_pixel)) + 2 * m;
  const int height =
      std::max(static_cast<int>(std::ceil((max_y - min_y) / options.metres_per_pixel)) + 2 * m,
               2 * m + 60);  // room for the legend
  const std::string summary =
      fmt::format("{}: {} relations, translational {:.4f} +- {:.4f} m", trajectory.name,
                  evaluation.errors.size(), evaluation.trans.abs_mean, evaluation.trans.abs_std);
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  constexpr double kScale = 0.4;
  int baseline = 0;
  const int text_width = cv::getTextSize(summary, kFont, kScale, 1, &baseline).width;
  cv::Mat image(height, std::max({width, 320, text_width + 2 * m}), CV_8UC3,
                cv::Scalar(255, 255, 255));
  const auto pixel = [&](double x, double y) {
    return cv::Point(
        static_cast<int>(std::lround((x - min_x) / options.metres_per_pixel)) + m,
        height - 1 - m - static_cast<int>(std::lround((y - min_y) / options.metres_per_pixel)));
  };
  for (std::size_t i = 1; i < trajectory.poses.size(); ++i) {
    const auto& a = trajectory.poses[i - 1];
    const auto& b = trajectory.poses[i];
    cv::line(image, pixel(a.x, a.y), pixel(b.x, b.y), cv::Scalar(170, 170, 170), 1, cv::LINE_AA);
  }
  std::vector<const RelationError*> order;
  order.reserve(evaluation.errors.size());
  for (const auto& e : evaluation.errors) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const RelationError* a, const RelationError* b) {
    return a->trans < b->trans;
  });
  for (const RelationError* e : order) {
    const auto& p = trajectory.poses.at(e->pose2);
    const Bgr c = error_colour(e->trans, options);
    cv::circle(image, pixel(p.x, p.y), 3, cv::Scalar(c.b, c.g, c.r), cv::FILLED, cv::LINE_AA);
  }
  // Legend: the colour scale with its ends and middle, and the figures.
  const int bar_x = m;
  const int bar_y = height - m + 8;
  const int bar_w = 200;
  for (int k = 0; k < bar_w; ++k) {
    const double e =
        options.error_low * std::pow(options.error_high / options.error_low, k / double(bar_w - 1));
    const Bgr c = error_colour(e, options);
    cv::line(image, {bar_x + k, bar_y}, {bar_x + k, bar_y + 8}, cv::Scalar(c.b, c.g, c.r));
  }
  const auto text = [&](const std::string& s, int x, int y) {
    cv::putText(image, s, {x, y}, kFont, kScale, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  };
  const double mid = std::sqrt(options.error_low * options.error_high);
  text(fmt::format("{:g} m", options.error_low), bar_x, bar_y + 22);
  text(fmt::format("{:g} m", mid), bar_x + bar_w / 2 - 15, bar_y + 22);
  text(fmt::format(">= {:g} m", options.error_high), bar_x + bar_w - 40, bar_y + 22);
  text(summary, m, std::min(m, 20));
  // Encoded in memory and written whole (sensornet/io/atomic_file.hpp).
  std::vector<uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) {
    throw std::runtime_error(png.string() + ": cannot encode the relations plot");
  }
  io::write_file(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace sensornet::eval
