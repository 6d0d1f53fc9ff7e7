# sensornet_registration: a sensor's local map against the robot's map, no initial guess
# needed (no DDS): global search by branch and bound over a correlative score (Olson, "Real-
# time correlative scan matching", ICRA 2009; Hess et al., ICRA 2016), then 2D point-to-line
# / point-to-point ICP refinement (Censi, "An ICP variant using a point-to-line metric",
# ICRA 2008).
find_package(Eigen3 REQUIRED)
add_library(sensornet_registration STATIC src/point_grid_index.cpp src/icp.cpp
  src/global_search.cpp src/score_profile.cpp src/match_covariance.cpp)
target_include_directories(sensornet_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sensornet_registration PUBLIC sensornet_messages sensornet_geometry
  PRIVATE Eigen3::Eigen sensornet_parallel)
sensornet_warnings(sensornet_registration)

# sensornet_registration_pcl: PCL's ICP / point-to-plane ICP / GICP as an alternate 2D
# backend (the baseline of bench/registration). Built only when PCL is found (libpcl-dev,
# deploy/install-deps.sh); PCL stays private to src/pcl_icp.cpp.
find_package(PCL 1.10 QUIET COMPONENTS common registration kdtree)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: sensornet_registration_pcl (PCL ICP/GICP backend) and its "
                 "test and benchmark are disabled (deploy/install-deps.sh installs libpcl-dev)")
  return()
endif()
message(STATUS "PCL ${PCL_VERSION} found: building sensornet_registration_pcl")
add_library(sensornet_registration_pcl STATIC src/pcl_icp.cpp)
# PCL's headers warn a lot under our warning set: SYSTEM, so -Werror stays on our code.
target_include_directories(sensornet_registration_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(sensornet_registration_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(sensornet_registration_pcl PUBLIC sensornet_registration
  PRIVATE ${PCL_LIBRARIES})
sensornet_warnings(sensornet_registration_pcl)
# GCC 12's -Warray-bounds false positive in Eigen's umeyama() (inlined from PCL's
# TransformationEstimationSVD, ICP's default solver): a warning raised after inlining,
# which SYSTEM does not silence. Off for this target only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sensornet_registration_pcl PRIVATE -Wno-array-bounds)
endif()
