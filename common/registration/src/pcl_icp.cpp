// PCL backends of pcl_icp.hpp. Everything PCL is confined to this file.

#include "sensornet/registration/pcl_icp.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/registration/transformation_estimation_point_to_plane.h>
#include <pcl/registration/warp_point_rigid_3d.h>
#include <Eigen/Core>

namespace sensornet::registration {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("PclIcpOptions::") + field + " " + what);
}

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

// Registration::nr_iterations_ is protected and has no getter: read it from a subclass.
template <class Base>
class WithIterations : public Base {
 public:
  int iterations() const { return this->nr_iterations_; }
};

template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> to_matrix(const Pose2D& p) {
  Eigen::Matrix<Scalar, 4, 4> m = Eigen::Matrix<Scalar, 4, 4>::Identity();
  const auto c = static_cast<Scalar>(std::cos(p.theta));
  const auto s = static_cast<Scalar>(std::sin(p.theta));
  m(0, 0) = c;
  m(0, 1) = -s;
  m(1, 0) = s;
  m(1, 1) = c;
  m(0, 3) = static_cast<Scalar>(p.x);
  m(1, 3) = static_cast<Scalar>(p.y);
  return m;
}

template <class Scalar>
Pose2D to_pose(const Eigen::Matrix<Scalar, 4, 4>& m) {
  return {static_cast<double>(m(0, 3)), static_cast<double>(m(1, 3)),
          std::atan2(static_cast<double>(m(1, 0)), static_cast<double>(m(0, 0)))};
}

template <class PointT>
typename pcl::PointCloud<PointT>::Ptr to_cloud(const std::vector<Point2D>& points) {
  auto cloud = std::make_shared<pcl::PointCloud<PointT>>();
  cloud->reserve(points.size());
  for (const auto& p : points) {
    PointT q;
    q.x = static_cast<float>(p.x);
    q.y = static_cast<float>(p.y);
    q.z = 0.0F;
    cloud->push_back(q);
  }
  return cloud;
}

IcpOptions normal_options(const PclIcpOptions& o) {
  IcpOptions n;
  n.normal_neighbours = o.normal_neighbours;
  n.normal_radius = o.normal_radius;
  n.normal_max_eigen_ratio = o.normal_max_eigen_ratio;
  return n;
}

// GICP covariances for points on vertical planes through the scan lines: U diag(1, 1, eps)
// U^T with U = (line direction, z, in-plane normal); the identity without a valid normal.
using Covariances = std::vector<Eigen::Matrix3d, Eigen::aligned_allocator<Eigen::Matrix3d>>;
std::shared_ptr<Covariances> plane_covariances(const std::vector<Point2D>& points,
                                               const PclIcpOptions& o) {
  const auto normals = estimate_normals(points, normal_options(o));
  auto out = std::make_shared<Covariances>();
  out->reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!normals.valid[i]) {
      out->push_back(Eigen::Matrix3d::Identity());
      continue;
    }
    const Eigen::Vector3d n(normals.normals[i].x, normals.normals[i].y, 0.0);
    // I - n n^T has 1 along the line direction and along z, 0 along n.
    out->push_back(Eigen::Matrix3d::Identity() - (1.0 - o.gicp_epsilon) * n * n.transpose());
  }
  return out;
}

// Inliers and RMS (point-to-point) of the source at `pose` against the target's k-d tree.
template <class PointT>
void fill_residuals(const pcl::PointCloud<PointT>& source, const pcl::KdTreeFLANN<PointT>& tree,
                    const Eigen::Matrix4f& pose, double inlier_distance, IcpResult& result) {
  pcl::Indices index(1);
  std::vector<float> sq(1);
  const double limit = inlier_distance * inlier_distance;
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : source) {
    PointT q = p;
    q.getVector4fMap() = pose * p.getVector4fMap();
    if (tree.nearestKSearch(q, 1, index, sq) < 1) continue;
    const auto d = static_cast<double>(sq[0]);
    if (d > limit) continue;
    sum += d;
    ++n;
  }
  result.inliers = n;
  result.rms_error = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

template <class Registration, class PointT>
void run(Registration& reg, const typename pcl::PointCloud<PointT>::Ptr& source,
         const typename pcl::PointCloud<PointT>::Ptr& target, const Pose2D& initial,
         const PclIcpOptions& o, IcpResult& result) {
  pcl::PointCloud<PointT> aligned;
  using Matrix4 = typename Registration::Matrix4;
  reg.align(aligned, to_matrix<typename Matrix4::Scalar>(initial));
  const Matrix4 final_pose = reg.getFinalTransformation();
  result.pose = to_pose(final_pose);
  result.iterations = reg.iterations();
  result.converged = reg.hasConverged();
  pcl::KdTreeFLANN<PointT> tree;
  tree.setInputCloud(target);
  fill_residuals(*source, tree, Eigen::Matrix4f(final_pose.template cast<float>()),
                 o.inlier_distance > 0.0 ? o.inlier_distance : o.max_correspondence_distance,
                 result);
}

template <class Registration>
void configure_icp(Registration& reg, const PclIcpOptions& o) {
  reg.setMaximumIterations(o.max_iterations);
  reg.setMaxCorrespondenceDistance(o.max_correspondence_distance);
  reg.setTransformationEpsilon(o.transformation_epsilon);
  if (o.rotation_epsilon > 0.0) reg.setTransformationRotationEpsilon(o.rotation_epsilon);
  reg.setEuclideanFitnessEpsilon(o.euclidean_fitness_epsilon);
}

void icp_point_to_point(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                        const Pose2D& initial, const PclIcpOptions& o, IcpResult& result) {
  using P = pcl::PointXYZ;
  const auto src = to_cloud<P>(source);
  const auto tgt = to_cloud<P>(target);
  WithIterations<pcl::IterativeClosestPoint<P, P>> icp;
  configure_icp(icp, o);
  icp.setTransformationEstimation(
      std::make_shared<pcl::registration::TransformationEstimation2D<P, P>>());
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  run<decltype(icp), P>(icp, src, tgt, initial, o, result);
}

void icp_point_to_plane(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                        const Pose2D& initial, const PclIcpOptions& o, IcpResult& result) {
  using P = pcl::PointNormal;
  const auto src = to_cloud<P>(source);
  for (auto& p : *src) p.normal_x = p.normal_y = p.normal_z = 0.0F;
  const auto normals = estimate_normals(target, normal_options(o));
  // Target points without a valid normal stay (so that their source counterparts do not
  // pair with a wrong neighbour) with a zero normal: no residual, as ours skips them.
  const auto tgt = to_cloud<P>(target);
  for (std::size_t i = 0; i < target.size(); ++i) {
    auto& q = (*tgt)[i];
    q.normal_x = normals.valid[i] ? static_cast<float>(normals.normals[i].x) : 0.0F;
    q.normal_y = normals.valid[i] ? static_cast<float>(normals.normals[i].y) : 0.0F;
    q.normal_z = 0.0F;
  }
  WithIterations<pcl::IterativeClosestPointWithNormals<P, P, double>> icp;
  configure_icp(icp, o);
  auto estimation =
      std::make_shared<pcl::registration::TransformationEstimationPointToPlane<P, P, double>>();
  estimation->setWarpFunction(
      std::make_shared<pcl::registration::WarpPointRigid3D<P, P, double>>());
  icp.setTransformationEstimation(estimation);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  run<decltype(icp), P>(icp, src, tgt, initial, o, result);
}

void gicp(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
          const Pose2D& initial, const PclIcpOptions& o, IcpResult& result) {
  using P = pcl::PointXYZ;
  const auto src = to_cloud<P>(source);
  const auto tgt = to_cloud<P>(target);
  WithIterations<pcl::GeneralizedIterativeClosestPoint<P, P>> reg;
  reg.setMaximumIterations(o.max_iterations);
  reg.setMaxCorrespondenceDistance(o.max_correspondence_distance);
  reg.setTransformationEpsilon(o.gicp_translation_epsilon);
  reg.setRotationEpsilon(o.gicp_rotation_epsilon);
  reg.setMaximumOptimizerIterations(o.gicp_optimizer_iterations);
  // Covariances after the clouds: setInputSource / setInputTarget reset them.
  reg.setInputSource(src);
  reg.setInputTarget(tgt);
  reg.setSourceCovariances(plane_covariances(source, o));
  reg.setTargetCovariances(plane_covariances(target, o));
  run<decltype(reg), P>(reg, src, tgt, initial, o, result);
}

}  // namespace

const char* to_string(PclVariant variant) {
  switch (variant) {
    case PclVariant::kIcp: return "icp";
    case PclVariant::kIcpPointToPlane: return "icp-point-to-plane";
    case PclVariant::kGicp: return "gicp";
  }
  return "?";
}

void PclIcpOptions::validate() const {
  require(variant == PclVariant::kIcp || variant == PclVariant::kIcpPointToPlane ||
              variant == PclVariant::kGicp,
          "variant", "is not a PclVariant");
  require(max_iterations > 0, "max_iterations", "must be > 0");
  require(positive(max_correspondence_distance), "max_correspondence_distance", "must be > 0");
  require(transformation_epsilon >= 0.0 && std::isfinite(transformation_epsilon),
          "transformation_epsilon", "must be >= 0");
  require(rotation_epsilon >= 0.0 && rotation_epsilon < 1.0, "rotation_epsilon",
          "must be in [0, 1) (a cosine; 0 = PCL's rule)");
  require(euclidean_fitness_epsilon >= 0.0 && std::isfinite(euclidean_fitness_epsilon),
          "euclidean_fitness_epsilon", "must be >= 0");
  require(positive(gicp_translation_epsilon), "gicp_translation_epsilon", "must be > 0");
  require(positive(gicp_rotation_epsilon), "gicp_rotation_epsilon", "must be > 0");
  require(normal_neighbours >= 3, "normal_neighbours", "must be >= 3");
  require(positive(normal_radius), "normal_radius", "must be > 0");
  require(normal_max_eigen_ratio > 0.0 && normal_max_eigen_ratio <= 1.0, "normal_max_eigen_ratio",
          "must be in (0, 1]");
  require(positive(gicp_epsilon) && gicp_epsilon <= 1.0, "gicp_epsilon", "must be in (0, 1]");
  require(gicp_optimizer_iterations > 0, "gicp_optimizer_iterations", "must be > 0");
  require(inlier_distance >= 0.0 && std::isfinite(inlier_distance), "inlier_distance",
          "must be >= 0");
}

IcpResult icp_pcl(const std::vector<Point2D>& source, const std::vector<Point2D>& target,
                  const Pose2D& initial, const PclIcpOptions& options) {
  options.validate();
  IcpResult result;
  result.pose = initial;
  if (source.size() < 3 || target.size() < 3) return result;
  switch (options.variant) {
    case PclVariant::kIcp: icp_point_to_point(source, target, initial, options, result); break;
    case PclVariant::kIcpPointToPlane:
      icp_point_to_plane(source, target, initial, options, result);
      break;
    case PclVariant::kGicp: gicp(source, target, initial, options, result); break;
  }
  return result;
}

}  // namespace sensornet::registration
