# Simulation tests: ray casting, device models, noise, walkers, the simulated source.
sensornet_test(sim_test world_test.cpp device_model_test.cpp simulated_lidar_test.cpp
               simulated_lidar_source_test.cpp)
target_link_libraries(sim_test PRIVATE sensornet_sim)
