#include "sensornet/messages/cdr.hpp"

#include <array>
#include <bit>
#include <concepts>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace sensornet::cdr {
namespace {

// XCDR1 aligns every primitive to its own size (8-byte ones to 8, unlike XCDR2's 4),
// counted from the end of the encapsulation header.
constexpr std::size_t kHeaderBytes = 4;

template <class T>
struct EnumBound;  // number of enumerators, to reject values no IDL enumerator has
template <>
struct EnumBound<HealthLevel> {
  static constexpr int32_t kCount = 3;
};
template <>
struct EnumBound<RegistrationState> {
  static constexpr int32_t kCount = 4;
};

template <class T>
struct IsVector : std::false_type {};
template <class E>
struct IsVector<std::vector<E>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class E, std::size_t N>
struct IsArray<std::array<E, N>> : std::true_type {};

template <class T>
concept Primitive = std::is_arithmetic_v<T>;

// The members of each struct in IDL order; one list serves the encoder and the decoder.
#define SENSORNET_CDR_FIELDS(T, ...)               \
  template <class IO, class M>                     \
  requires std::same_as<std::remove_const_t<M>, T> \
  void fields(IO& io, M& m) { __VA_ARGS__ }        \
  constexpr std::string_view type_label(const T*) { return #T; }

SENSORNET_CDR_FIELDS(Time, io("sec", m.sec); io("nanosec", m.nanosec);)
SENSORNET_CDR_FIELDS(Header, io("stamp", m.stamp); io("frame_id", m.frame_id);)
SENSORNET_CDR_FIELDS(Point2D, io("x", m.x); io("y", m.y);)
SENSORNET_CDR_FIELDS(Pose2D, io("x", m.x); io("y", m.y); io("theta", m.theta);)
SENSORNET_CDR_FIELDS(Pose2DWithCovariance, io("pose", m.pose); io("covariance", m.covariance);)
SENSORNET_CDR_FIELDS(Twist2D, io("vx", m.vx); io("vy", m.vy); io("omega", m.omega);)
SENSORNET_CDR_FIELDS(TimedPose2D, io("stamp", m.stamp); io("pose", m.pose);)
SENSORNET_CDR_FIELDS(LaserScan, io("header", m.header); io("sensor_id", m.sensor_id);
                     io("angle_min", m.angle_min); io("angle_increment", m.angle_increment);
                     io("time_increment", m.time_increment); io("scan_time", m.scan_time);
                     io("range_min", m.range_min); io("range_max", m.range_max);
                     io("ranges", m.ranges); io("intensities", m.intensities);)
SENSORNET_CDR_FIELDS(OccupancyGrid, io("header", m.header); io("map_id", m.map_id);
                     io("resolution", m.resolution); io("width", m.width); io("height", m.height);
                     io("origin", m.origin); io("data", m.data);)
SENSORNET_CDR_FIELDS(Odometry, io("header", m.header); io("robot_id", m.robot_id);
                     io("pose", m.pose); io("twist", m.twist);)
SENSORNET_CDR_FIELDS(RobotPose, io("header", m.header); io("robot_id", m.robot_id);
                     io("pose", m.pose);)
SENSORNET_CDR_FIELDS(Trajectory, io("header", m.header); io("robot_id", m.robot_id);
                     io("poses", m.poses);)
SENSORNET_CDR_FIELDS(SensorPoseEstimate, io("header", m.header); io("sensor_id", m.sensor_id);
                     io("pose", m.pose); io("fit_score", m.fit_score); io("overlap", m.overlap);
                     io("state", m.state); io("reason", m.reason);)
SENSORNET_CDR_FIELDS(Counter, io("name", m.name); io("value", m.value);)
SENSORNET_CDR_FIELDS(NodeStatus, io("header", m.header); io("node_id", m.node_id);
                     io("role", m.role); io("version", m.version); io("vendor", m.vendor);
                     io("uptime_s", m.uptime_s); io("health", m.health); io("counters", m.counters);
                     io("last_error", m.last_error);)
SENSORNET_CDR_FIELDS(MotionEvent, io("header", m.header); io("sensor_id", m.sensor_id);
                     io("point_count", m.point_count); io("region_min", m.region_min);
                     io("region_max", m.region_max); io("centroid", m.centroid);
                     io("points", m.points);)
SENSORNET_CDR_FIELDS(GraphNode, io("pose", m.pose); io("kind", m.kind); io("fixed", m.fixed);)
SENSORNET_CDR_FIELDS(GraphEdge, io("from", m.from); io("to", m.to); io("measured", m.measured);
                     io("information", m.information); io("loss", m.loss);
                     io("loss_scale", m.loss_scale); io("active", m.active);)
SENSORNET_CDR_FIELDS(RobotGraph, io("header", m.header); io("robot_id", m.robot_id);
                     io("revision", m.revision); io("nodes", m.nodes); io("edges", m.edges);
                     io("submap_nodes", m.submap_nodes);)
#undef SENSORNET_CDR_FIELDS

template <Primitive P>
P byteswap(P v) {
  std::array<uint8_t, sizeof(P)> b;
  std::memcpy(b.data(), &v, sizeof(P));
  for (std::size_t i = 0; i < sizeof(P) / 2; ++i) std::swap(b[i], b[sizeof(P) - 1 - i]);
  std::memcpy(&v, b.data(), sizeof(P));
  return v;
}

class Encoder {
 public:
  Encoder() : out_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, no options

  template <class T>
  void operator()(const char* /*name*/, const T& v) {
    if constexpr (Primitive<T>) {
      put(v);
    } else if constexpr (std::is_enum_v<T>) {
      put(static_cast<int32_t>(v));
    } else if constexpr (std::same_as<T, std::string>) {
      put(static_cast<uint32_t>(v.size() + 1));
      out_.insert(out_.end(), v.begin(), v.end());
      out_.push_back(0);
    } else if constexpr (IsVector<T>::value) {
      put(static_cast<uint32_t>(v.size()));
      elements(v.data(), v.size());
    } else if constexpr (IsArray<T>::value) {
      elements(v.data(), v.size());
    } else {
      fields(*this, v);
    }
  }

  std::vector<uint8_t> take() { return std::move(out_); }

 private:
  void align(std::size_t n) {
    while ((out_.size() - kHeaderBytes) % n != 0) out_.push_back(0);
  }
  template <Primitive P>
  void put(P v) {
    align(sizeof(P));
    if constexpr (std::endian::native == std::endian::big) v = byteswap(v);
    const auto* b = reinterpret_cast<const uint8_t*>(&v);
    out_.insert(out_.end(), b, b + sizeof(P));
  }
  template <class E>
  void elements(const E* data, std::size_t n) {
    if constexpr (Primitive<E> && std::endian::native == std::endian::little) {
      if (n == 0) return;
      align(sizeof(E));  // a block of primitives: one copy
      const auto* b = reinterpret_cast<const uint8_t*>(data);
      out_.insert(out_.end(), b, b + n * sizeof(E));
    } else {
      for (std::size_t i = 0; i < n; ++i) (*this)("", data[i]);
    }
  }

  std::vector<uint8_t> out_;
};

class Decoder {
 public:
  Decoder(std::span<const uint8_t> in, std::string_view type) : in_(in), type_(type) {
    if (in.size() < kHeaderBytes)
      fail("payload of " + std::to_string(in.size()) + " bytes has no encapsulation header");
    if (in[0] != 0x00 || (in[1] != 0x00 && in[1] != 0x01))
      fail("encapsulation " + hex(in[0]) + " " + hex(in[1]) +
           " is not XCDR1 (00 00 CDR_BE or 00 01 CDR_LE)");
    swap_ = (in[1] == 0x01) != (std::endian::native == std::endian::little);
    pos_ = kHeaderBytes;
  }

  template <class T>
  void operator()(const char* name, T& v) {
    path_.push_back(name);
    if constexpr (std::same_as<T, bool>) {
      // Both vendors reject any other byte; copying it into a bool would be undefined.
      const auto raw = get<uint8_t>();
      if (raw > 1) fail("boolean byte " + std::to_string(raw) + " is neither 0 nor 1");
      v = raw == 1;
    } else if constexpr (Primitive<T>) {
      v = get<T>();
    } else if constexpr (std::is_enum_v<T>) {
      const auto raw = get<int32_t>();
      if (raw < 0 || raw >= EnumBound<T>::kCount)
        fail("enum value " + std::to_string(raw) + " has no enumerator");
      v = static_cast<T>(raw);
    } else if constexpr (std::same_as<T, std::string>) {
      const auto n = get<uint32_t>();
      if (n == 0) {  // not strictly CDR, but harmless: an empty string
        v.clear();
      } else {
        need(n, "string of " + std::to_string(n) + " bytes");
        if (in_[pos_ + n - 1] != 0) fail("string not NUL-terminated");
        v.assign(reinterpret_cast<const char*>(in_.data() + pos_), n - 1);
        pos_ += n;
      }
    } else if constexpr (IsVector<T>::value) {
      using E = typename T::value_type;
      const auto n = get<uint32_t>();
      // Every element takes at least one byte: a length beyond what is left is damage,
      // caught before it allocates.
      if (n > in_.size() - pos_)
        fail("sequence of " + std::to_string(n) + " elements but " +
             std::to_string(in_.size() - pos_) + " bytes left");
      v.resize(n);
      elements(v.data(), v.size(), static_cast<E*>(nullptr));
    } else if constexpr (IsArray<T>::value) {
      elements(v.data(), v.size(), static_cast<typename T::value_type*>(nullptr));
    } else {
      fields(*this, v);
    }
    path_.pop_back();
  }

  void finish() {
    // Cyclone pads the payload to a multiple of 4.
    const std::size_t left = in_.size() - pos_;
    if (left > 3) fail(std::to_string(left) + " bytes left over after the last field");
  }

 private:
  template <Primitive P>
  P get() {
    align(sizeof(P));
    need(sizeof(P), std::to_string(sizeof(P)) + "-byte value");
    P v;
    std::memcpy(&v, in_.data() + pos_, sizeof(P));
    pos_ += sizeof(P);
    return swap_ ? byteswap(v) : v;
  }
  template <class E>
  void elements(E* data, std::size_t n, E*) {
    if constexpr (Primitive<E> && !std::same_as<E, bool>) {
      if (n == 0) return;
      align(sizeof(E));
      need(n * sizeof(E), std::to_string(n) + " elements");
      std::memcpy(data, in_.data() + pos_, n * sizeof(E));
      pos_ += n * sizeof(E);
      if (swap_)
        for (std::size_t i = 0; i < n; ++i) data[i] = byteswap(data[i]);
    } else {
      for (std::size_t i = 0; i < n; ++i) (*this)("[]", data[i]);
    }
  }
  void align(std::size_t n) {
    const std::size_t rel = pos_ - kHeaderBytes;
    pos_ += (n - rel % n) % n;
  }
  void need(std::size_t n, const std::string& what) {
    if (pos_ > in_.size() || n > in_.size() - pos_)
      fail(what + " runs past the end of the " + std::to_string(in_.size()) + "-byte payload");
  }
  static std::string hex(uint8_t b) {
    constexpr char kDigits[] = "0123456789abcdef";
    return {kDigits[b >> 4], kDigits[b & 15]};
  }
  [[noreturn]] void fail(const std::string& what) const {
    std::string where(type_);
    for (const char* p : path_) {
      if (std::string_view(p) == "[]") {
        where += "[]";
      } else {
        where += '.';
        where += p;
      }
    }
    throw DecodeError(where + " at byte " + std::to_string(pos_) + ": " + what);
  }

  std::span<const uint8_t> in_;
  std::string_view type_;
  std::vector<const char*> path_;
  std::size_t pos_ = 0;
  bool swap_ = false;
};

template <class T>
std::vector<uint8_t> encode_any(const T& m) {
  Encoder e;
  fields(e, m);
  return e.take();
}

}  // namespace

template <class T>
T decode(std::span<const uint8_t> payload) {
  T m;
  Decoder d(payload, type_label(static_cast<const T*>(nullptr)));
  fields(d, m);
  d.finish();
  return m;
}

#define SENSORNET_CDR_TYPE(T)                                       \
  std::vector<uint8_t> encode(const T& m) { return encode_any(m); } \
  template T decode<T>(std::span<const uint8_t> payload);

SENSORNET_CDR_TYPE(LaserScan)
SENSORNET_CDR_TYPE(OccupancyGrid)
SENSORNET_CDR_TYPE(Odometry)
SENSORNET_CDR_TYPE(RobotPose)
SENSORNET_CDR_TYPE(Trajectory)
SENSORNET_CDR_TYPE(SensorPoseEstimate)
SENSORNET_CDR_TYPE(NodeStatus)
SENSORNET_CDR_TYPE(MotionEvent)
SENSORNET_CDR_TYPE(RobotGraph)
#undef SENSORNET_CDR_TYPE

}  // namespace sensornet::cdr
