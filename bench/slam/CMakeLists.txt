# SLAM comparison against MRPT's rbpf-slam on the CARMEN logs (run_slam_comparison.sh).
# Optional: built only when MRPT 2.x is installed (deploy/install-bench-deps.sh);
# without it the build goes on and only this comparison is disabled.
find_package(MRPT 2 QUIET COMPONENTS obs maps slam io poses config serialization)
set(_sensornet_mrpt_targets mrpt::obs mrpt::maps mrpt::slam mrpt::io mrpt::poses mrpt::config
    mrpt::serialization)
set(_sensornet_mrpt_ok ${MRPT_FOUND})
foreach(_t IN LISTS _sensornet_mrpt_targets)
  if(NOT TARGET ${_t})
    set(_sensornet_mrpt_ok FALSE)
  endif()
endforeach()

if(NOT _sensornet_mrpt_ok)
  message(STATUS "MRPT not found: the SLAM comparison with MRPT rbpf-slam is disabled "
                 "(deploy/install-bench-deps.sh installs it)")
  return()
endif()
message(STATUS "MRPT ${MRPT_VERSION} found: building sensornet-carmen2rawlog and sensornet-mrpt-trajectory")

# CARMEN log -> MRPT rawlog (actions-observations) for rbpf-slam.
add_executable(sensornet-carmen2rawlog carmen_to_rawlog.cpp)
target_link_libraries(sensornet-carmen2rawlog PRIVATE sensornet_logs mrpt::obs mrpt::io mrpt::poses
                      mrpt::serialization CLI11::CLI11)
sensornet_warnings(sensornet-carmen2rawlog)

# rbpf-slam's most likely path -> one pose per scan.
add_executable(sensornet-mrpt-trajectory mrpt_trajectory.cpp)
target_link_libraries(sensornet-mrpt-trajectory PRIVATE mrpt::slam mrpt::obs mrpt::io mrpt::poses
                      mrpt::config mrpt::serialization CLI11::CLI11)
sensornet_warnings(sensornet-mrpt-trajectory)
