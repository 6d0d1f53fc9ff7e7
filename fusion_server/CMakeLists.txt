# Registration (no DDS): global search, then ICP refinement.
add_subdirectory(registration/icp)
add_subdirectory(registration/global)
add_subdirectory(core)
