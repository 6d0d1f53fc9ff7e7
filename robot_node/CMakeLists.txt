# Filled by later issues.
add_subdirectory(sim)
