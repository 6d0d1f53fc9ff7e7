#pragma once
// A fixed sensor's recent scans, reduced to one: the median range of each beam over the
// last `window` scans taken at least `min_interval` apart. A static lidar's range noise
// is large next to the accuracy wanted (URG-04LX: 3 % of range, 12 cm at 4 m), and a
// local map at 5 cm cells blurs walls over several cells; the per-beam median over 40
// scans brings the noise down ~5x and is untouched by a robot or a person crossing a
// beam for less than half the window (20 s by default). ICP aligns these points.
//
// The median can be taken as of a time: the newest `window` scans stamped no later than
// it. fusion_server takes it as of the robot map it registers on, so the scans that
// arrived after that map (how many depends on the pace: live, a replay at 10x, one as
// fast as possible) do not change what is registered. It keeps `window` more scans than
// it uses for that.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "sensornet/messages/common.hpp"
#include "sensornet/messages/laser_scan.hpp"

namespace sensornet::fusion {

struct ScanMedianOptions {
  std::size_t window = 40;    // scans kept
  double min_interval = 0.5;  // s between scans kept (stamps)
  double range_cutoff = 5.0;  // m: longer medians are not used
  double min_valid = 0.5;     // fraction of the window a beam needs valid returns in
  void validate() const;
};

class ScanMedian {
 public:
  explicit ScanMedian(const ScanMedianOptions& options = {});
  // A scan with another beam layout than the kept ones starts the window over.
  void add(const LaserScan& scan);
  void reset();
  // The median points in the lidar's frame over the newest `window` scans stamped at or
  // before `up_to` (s; all kept scans by default). Empty when there are none.
  std::vector<Point2D> points(double up_to = kAll) const;
  // How many scans points(up_to) takes the median of.
  std::size_t scans(double up_to = kAll) const;

  static constexpr double kAll = std::numeric_limits<double>::infinity();

 private:
  ScanMedianOptions options_;
  float angle_min_ = 0.0F, angle_increment_ = 0.0F;
  std::size_t beams_ = 0;
  // The rows used for a median as of up_to, newest first.
  std::vector<std::size_t> rows_up_to(double up_to) const;

  std::vector<float> ranges_;   // capacity x beams ring; NaN = no valid return
  std::vector<double> stamps_;  // per row
  std::size_t capacity_ = 0;    // 2 x window: a window as of a time a little back
  std::size_t next_ = 0, count_ = 0;
  double last_stamp_ = -1e300;
};

}  // namespace sensornet::fusion
