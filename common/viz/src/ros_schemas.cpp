#include "sensornet/viz/ros_schemas.hpp"

#include <initializer_list>
#include <map>

namespace sensornet::viz {
namespace {

// One .msg per type, as the ROS 2 packages define them (comments left out: they carry no
// layout). Types are named as a .msg names them (pkg/Type); a bare name is the package's own.
const std::map<std::string_view, std::string_view>& definitions() {
  static const std::map<std::string_view, std::string_view> d = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
      {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/PoseWithCovarianceStamped",
       "std_msgs/Header header\nPoseWithCovariance pose\n"},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n"},
      {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"nav_msgs/MapMetaData",
       "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
       "geometry_msgs/Pose origin\n"},
      {"nav_msgs/OccupancyGrid", "std_msgs/Header header\nMapMetaData info\nint8[] data\n"},
      {"nav_msgs/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"},
      {"sensor_msgs/LaserScan",
       "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
       "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
       "float32[] ranges\nfloat32[] intensities\n"},
      {"foxglove_msgs/Color", "float64 r\nfloat64 g\nfloat64 b\nfloat64 a\n"},
      {"foxglove_msgs/KeyValuePair", "string key\nstring value\n"},
      {"foxglove_msgs/ArrowPrimitive",
       "geometry_msgs/Pose pose\nfloat64 shaft_length\nfloat64 shaft_diameter\n"
       "float64 head_length\nfloat64 head_diameter\nfoxglove_msgs/Color color\n"},
      {"foxglove_msgs/CubePrimitive",
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\nfoxglove_msgs/Color color\n"},
      {"foxglove_msgs/SpherePrimitive",
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\nfoxglove_msgs/Color color\n"},
      {"foxglove_msgs/CylinderPrimitive",
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 size\nfloat64 bottom_scale\n"
       "float64 top_scale\nfoxglove_msgs/Color color\n"},
      {"foxglove_msgs/LinePrimitive",
       "uint8 LINE_STRIP=0\nuint8 LINE_LOOP=1\nuint8 LINE_LIST=2\nuint8 type\n"
       "geometry_msgs/Pose pose\nfloat64 thickness\nbool scale_invariant\n"
       "geometry_msgs/Point[] points\nfoxglove_msgs/Color color\nfoxglove_msgs/Color[] colors\n"
       "uint32[] indices\n"},
      {"foxglove_msgs/TriangleListPrimitive",
       "geometry_msgs/Pose pose\ngeometry_msgs/Point[] points\nfoxglove_msgs/Color color\n"
       "foxglove_msgs/Color[] colors\nuint32[] indices\n"},
      {"foxglove_msgs/TextPrimitive",
       "geometry_msgs/Pose pose\nbool billboard\nfloat64 font_size\nbool scale_invariant\n"
       "foxglove_msgs/Color color\nstring text\n"},
      {"foxglove_msgs/ModelPrimitive",
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nfoxglove_msgs/Color color\n"
       "bool override_color\nstring url\nstring media_type\nuint8[] data\n"},
      {"foxglove_msgs/SceneEntityDeletion",
       "uint8 MATCHING_ID=0\nuint8 ALL=1\nbuiltin_interfaces/Time timestamp\nuint8 type\n"
       "string id\n"},
      {"foxglove_msgs/SceneEntity",
       "builtin_interfaces/Time timestamp\nstring frame_id\nstring id\n"
       "builtin_interfaces/Duration lifetime\nbool frame_locked\n"
       "foxglove_msgs/KeyValuePair[] metadata\nfoxglove_msgs/ArrowPrimitive[] arrows\n"
       "foxglove_msgs/CubePrimitive[] cubes\nfoxglove_msgs/SpherePrimitive[] spheres\n"
       "foxglove_msgs/CylinderPrimitive[] cylinders\nfoxglove_msgs/LinePrimitive[] lines\n"
       "foxglove_msgs/TriangleListPrimitive[] triangles\nfoxglove_msgs/TextPrimitive[] texts\n"
       "foxglove_msgs/ModelPrimitive[] models\n"},
      {"foxglove_msgs/SceneUpdate",
       "foxglove_msgs/SceneEntityDeletion[] deletions\nfoxglove_msgs/SceneEntity[] entities\n"},
  };
  return d;
}

// `root` (pkg/Type) and its dependencies, in the order listed.
std::string schema_text(std::string_view root, std::initializer_list<std::string_view> deps) {
  std::string text(definitions().at(root));
  for (const std::string_view d : deps) {
    text += std::string(80, '=') + "\nMSG: ";
    text += d;
    text += '\n';
    text += definitions().at(d);
  }
  return text;
}

}  // namespace

const RosSchema& occupancy_grid_schema() {
  static const RosSchema s{
      "nav_msgs/msg/OccupancyGrid",
      schema_text("nav_msgs/OccupancyGrid",
                  {"std_msgs/Header", "builtin_interfaces/Time", "nav_msgs/MapMetaData",
                   "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"})};
  return s;
}

const RosSchema& laser_scan_schema() {
  static const RosSchema s{
      "sensor_msgs/msg/LaserScan",
      schema_text("sensor_msgs/LaserScan", {"std_msgs/Header", "builtin_interfaces/Time"})};
  return s;
}

const RosSchema& path_schema() {
  static const RosSchema s{
      "nav_msgs/msg/Path",
      schema_text("nav_msgs/Path",
                  {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseStamped",
                   "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"})};
  return s;
}

const RosSchema& pose_with_covariance_stamped_schema() {
  static const RosSchema s{
      "geometry_msgs/msg/PoseWithCovarianceStamped",
      schema_text("geometry_msgs/PoseWithCovarianceStamped",
                  {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
                   "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion"})};
  return s;
}

const RosSchema& odometry_schema() {
  static const RosSchema s{
      "nav_msgs/msg/Odometry",
      schema_text(
          "nav_msgs/Odometry",
          {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
           "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
           "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist", "geometry_msgs/Vector3"})};
  return s;
}

const RosSchema& tf_message_schema() {
  static const RosSchema s{
      "tf2_msgs/msg/TFMessage",
      schema_text("tf2_msgs/TFMessage", {"geometry_msgs/TransformStamped", "std_msgs/Header",
                                         "builtin_interfaces/Time", "geometry_msgs/Transform",
                                         "geometry_msgs/Vector3", "geometry_msgs/Quaternion"})};
  return s;
}

const RosSchema& scene_update_schema() {
  static const RosSchema s{
      "foxglove_msgs/msg/SceneUpdate",
      schema_text("foxglove_msgs/SceneUpdate",
                  {"foxglove_msgs/SceneEntityDeletion", "builtin_interfaces/Time",
                   "foxglove_msgs/SceneEntity", "builtin_interfaces/Duration",
                   "foxglove_msgs/KeyValuePair", "foxglove_msgs/ArrowPrimitive",
                   "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
                   "foxglove_msgs/Color", "foxglove_msgs/CubePrimitive", "geometry_msgs/Vector3",
                   "foxglove_msgs/SpherePrimitive", "foxglove_msgs/CylinderPrimitive",
                   "foxglove_msgs/LinePrimitive", "foxglove_msgs/TriangleListPrimitive",
                   "foxglove_msgs/TextPrimitive", "foxglove_msgs/ModelPrimitive"})};
  return s;
}

}  // namespace sensornet::viz
