# Registration (no DDS): global search, then ICP refinement.
add_subdirectory(registration/icp)
add_subdirectory(registration/global)
# PCL's ICP / GICP as an alternate backend (only when PCL is installed).
add_subdirectory(registration/pcl)
