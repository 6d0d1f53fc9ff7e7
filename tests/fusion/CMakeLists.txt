foreach(t registration_pipeline_test map_joiner_test fusion_core_test joint_graph_test
        map_joining_test)
  sensornet_test(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE sensornet_fusion sensornet_sensor_node sensornet_sim
                        sensornet_worlds sensornet_logs)
  target_compile_definitions(${t} PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}")
endforeach()

foreach(t scan_fit_test scan_median_test field_refinement_test fusion_state_store_test)
  sensornet_test(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE sensornet_fusion)
endforeach()
