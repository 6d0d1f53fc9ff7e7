# sensornet_icp_pcl: PCL's ICP / point-to-plane ICP / GICP as an alternate 2D backend
# (the baseline of bench/registration). Built only when PCL is found (libpcl-dev,
# deploy/install-deps.sh); PCL stays private to src/pcl_icp.cpp.
find_package(PCL 1.10 QUIET COMPONENTS common registration kdtree)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: sensornet_icp_pcl (PCL ICP/GICP backend) and its test and "
                 "benchmark are disabled (deploy/install-deps.sh installs libpcl-dev)")
  return()
endif()
message(STATUS "PCL ${PCL_VERSION} found: building sensornet_icp_pcl")

add_library(sensornet_icp_pcl STATIC src/pcl_icp.cpp)
target_include_directories(sensornet_icp_pcl PUBLIC include)
# PCL's headers warn a lot under our warning set: SYSTEM, so -Werror stays on our code.
target_include_directories(sensornet_icp_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(sensornet_icp_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(sensornet_icp_pcl PUBLIC sensornet_icp PRIVATE ${PCL_LIBRARIES})
sensornet_warnings(sensornet_icp_pcl)
# GCC 12's -Warray-bounds false positive in Eigen's umeyama() (inlined from PCL's
# TransformationEstimationSVD, ICP's default solver): a warning raised after inlining,
# which SYSTEM does not silence. Off for this target only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(sensornet_icp_pcl PRIVATE -Wno-array-bounds)
endif()
