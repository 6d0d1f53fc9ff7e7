
sensornet_test(robot_node_live_test robot_node_live_test.cpp)
target_link_libraries(robot_node_live_test PRIVATE sensornet_robot_sim)
target_compile_definitions(robot_node_live_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>" SENSORNET_SIM_ROBOT="$<TARGET_FILE:sensornet-sim-robot>")
add_dependencies(robot_node_live_test robot_node sensornet-sim-robot)

# The start-up race forced on every vendor pair: robot_node started after the driver's first
# samples went out still places the first scan.
sensornet_test(robot_node_late_test robot_node_late_test.cpp)
target_link_libraries(robot_node_late_test PRIVATE sensornet_robot_sim sensornet_worlds)
target_compile_definitions(robot_node_late_test PRIVATE SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>")
add_dependencies(robot_node_late_test robot_node)

sensornet_cli_tests(robot_node)

# Offline mode writes every file the issue names, and the map is a real map.
add_test(NAME robot_node.offline_outputs
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/offline' && '$<TARGET_FILE:robot_node>' --carmen '${SENSORNET_DATA_DIR}/carmen/orebro-noisy.log.gz' --out '${CMAKE_CURRENT_BINARY_DIR}/offline' --particles 5 --quiet && for f in trajectory.txt map.pgm map.yaml map.png stats.json; do test -s '${CMAKE_CURRENT_BINARY_DIR}/offline/'$f || exit 1; done && test $(wc -l < '${CMAKE_CURRENT_BINARY_DIR}/offline/trajectory.txt') -eq 237")

# The logic the live node and the run over recordings share.
sensornet_test(robot_core_test robot_core_test.cpp)
target_link_libraries(robot_core_test PRIVATE sensornet_robot_node)

# Over a recording: robot_node.offline_runs runs `robot_node --input` twice over the
# scenario recording (fixture offline_recording, tests/scenario); the test cases compare the
# runs, the path with the truth, robot.mcap with what the live node publishes, and feed
# damaged inputs.
add_test(NAME robot_node.offline_runs
  COMMAND sh -c "rm -rf '${SENSORNET_OFFLINE_DIR}/robot_a' '${SENSORNET_OFFLINE_DIR}/robot_b' && for run in a b; do '$<TARGET_FILE:robot_node>' --input '${SENSORNET_OFFLINE_DIR}/rooms.mcap' --out '${SENSORNET_OFFLINE_DIR}/robot_'$run --quiet --log-level warn || exit 1; done")
set_tests_properties(robot_node.offline_runs PROPERTIES
  FIXTURES_SETUP offline_robot FIXTURES_REQUIRED offline_recording TIMEOUT 300)
find_package(nlohmann_json REQUIRED)
sensornet_test(robot_node_offline_test robot_node_offline_test.cpp FIXTURES offline_robot)
target_link_libraries(robot_node_offline_test PRIVATE sensornet_recording sensornet_mcap
  sensornet_scenario_spec sensornet_robot_sim nlohmann_json::nlohmann_json)
target_compile_definitions(robot_node_offline_test PRIVATE
  SENSORNET_OFFLINE_DIR="${SENSORNET_OFFLINE_DIR}"
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  SENSORNET_NO_NETWORK="$<TARGET_FILE:sensornet_no_network>")
add_dependencies(robot_node_offline_test robot_node sensornet_no_network)

sensornet_test(odometry_buffer_test odometry_buffer_test.cpp)
target_link_libraries(odometry_buffer_test PRIVATE sensornet_robot_node)

sensornet_test(carmen_input_test carmen_input_test.cpp)
target_link_libraries(carmen_input_test PRIVATE sensornet_robot_node)

# The SLAM benchmark (Kümmerle et al. 2009) as regression guards, not as the benchmark
# (bench/slam/ and docs/benchmarks.md hold that). Bounds: a few times the figures measured
# when they were set (docs/benchmarks.md), far below what the filter scored before
# (Intel 0.776 m, FR079 2.133 m): they catch a broken filter, not a 1 cm drift.
set(SENSORNET_BENCHMARK_DIR "${SENSORNET_DATA_DIR}/benchmark")
set(_eval "$<TARGET_FILE:sensornet-eval>")
set(_robot "$<TARGET_FILE:robot_node>")
set(_out "${CMAKE_CURRENT_BINARY_DIR}/benchmark")
# Measured with the back end on (--backend on, docs/benchmarks.md): Intel 0.0228 m / 0.27 deg,
# FR079 0.031 m / 0.44 deg; with node_travel moved +-15 % the same code scores 0.018-0.023 m
# on Intel and 0.031 m on FR079 in all seven runs, so the bounds sit at about twice the worst
# of those; the front end alone: Intel 0.218, FR079 0.049 m.
# Peak memory: at most the issue's 300 MB (Intel 238 MB, FR079 204 MB with the default
# search_cache_mb; 320 MB when every search pyramid was kept).
# Under ASan (make sanitize) its shadow memory and 256 MB quarantine come on top (Intel
# 818 MB, FR079 759 MB there): the memory bound is this build's, not that one's.
set(_max_rss 300)
if(SENSORNET_SANITIZE)
  set(_max_rss 2000)
endif()
set(_bound_intel 0.05)
set(_rot_intel 0.6)
set(_bound_fr079 0.06)
set(_rot_fr079 1.0)
foreach(log intel fr079)
  add_test(NAME robot_node.benchmark_${log}
    COMMAND sh -c "rm -rf '${_out}/${log}' && '${_robot}' --carmen '${SENSORNET_BENCHMARK_DIR}/${log}-raw.log.gz' --out '${_out}/${log}' --backend on --quiet --log-level warn && '${_eval}' relations '${_out}/${log}/trajectory.txt' '${SENSORNET_BENCHMARK_DIR}/${log}.relations' --min-used 1000 --max-trans ${_bound_${log}} --max-rot ${_rot_${log}} && awk -F': *' '/\"peak_rss_mb\"/ { found = 1; if ($2 + 0 > ${_max_rss}) { print \"peak RSS \" $2 \" MB > ${_max_rss} MB\"; bad = 1 } } END { exit bad || !found }' '${_out}/${log}/stats.json'")
  # The whole Intel log: a minute or two of background optimisation (docs/benchmarks.md).
  set_tests_properties(robot_node.benchmark_${log} PROPERTIES TIMEOUT 900)
endforeach()

# CARMEN variants on slices of the raw logs (the first 3000 lines: ~1000 scans, ~200 s):
# - Unix timestamps written to the microsecond: scored against the benchmark's relations,
#   which name scans by their 16-digit stamps (with 6 significant digits none would match);
# - a FLASER-only log (no ODOM lines: the odometry inside each FLASER line) gives the same
#   relations as the log with its ODOM lines when those cannot be used (Intel's stamps);
# - the same bytes for 1 and 2 worker threads (FastSLAM's, so the back end is off).
add_test(NAME robot_node.carmen_variants
  COMMAND sh -c "set -e; d='${_out}/slices'; rm -rf \"$d\"; mkdir -p \"$d\"; printf 'slam:\\n  track_scans: true\\nbackend:\\n  enabled: false\\n' > \"$d/track.yaml\"; gzip -dc '${SENSORNET_BENCHMARK_DIR}/intel-raw.log.gz' | head -n 3000 > \"$d/intel.log\"; grep -v '^ODOM' \"$d/intel.log\" > \"$d/intel-flaser.log\"; gzip -dc '${SENSORNET_BENCHMARK_DIR}/fr079-raw.log.gz' | head -n 3000 > \"$d/fr079.log\"; for v in intel intel-flaser fr079; do '${_robot}' --config \"$d/track.yaml\" --carmen \"$d/$v.log\" --out \"$d/$v\" --threads 1 --quiet --log-level warn; done; '${_robot}' --config \"$d/track.yaml\" --carmen \"$d/fr079.log\" --out \"$d/fr079-2\" --threads 2 --quiet --log-level warn; cmp \"$d/fr079/trajectory.txt\" \"$d/fr079-2/trajectory.txt\"; cmp \"$d/intel/trajectory.txt\" \"$d/intel-flaser/trajectory.txt\"; '${_eval}' relations \"$d/intel/trajectory.txt\" '${SENSORNET_BENCHMARK_DIR}/intel.relations' --min-used 20 --max-trans 0.1; '${_eval}' relations \"$d/fr079/trajectory.txt\" '${SENSORNET_BENCHMARK_DIR}/fr079.relations' --min-used 20 --max-trans 0.1")
set_tests_properties(robot_node.carmen_variants PROPERTIES TIMEOUT 300)

# The back end on a slice of FR079 (closure searches in 2 heading partitions): the same
# bytes (path, map and graph.g2o) whether the partitions run on 1 or 2 threads, whether the
# optimisations run in the background or inline, and whether every search pyramid is kept or each one is
# rebuilt from its submap's scans for every search (search_cache_mb 0).
add_test(NAME robot_node.backend_determinism
  COMMAND sh -c "set -e; d='${_out}/backend-det'; rm -rf \"$d\"; mkdir -p \"$d\"; gzip -dc '${SENSORNET_BENCHMARK_DIR}/fr079-raw.log.gz' | head -n 6000 > \"$d/fr079.log\"; printf 'backend:\\n  search_partitions: 2\\n' > \"$d/a.yaml\"; printf 'backend:\\n  search_partitions: 2\\n  search_threads: 2\\n' > \"$d/t2.yaml\"; printf 'backend:\\n  search_partitions: 2\\n  background: false\\n' > \"$d/inline.yaml\"; printf 'backend:\\n  search_partitions: 2\\n  search_cache_mb: 0\\n' > \"$d/nocache.yaml\"; for v in a t2 inline nocache; do '${_robot}' --config \"$d/$v.yaml\" --carmen \"$d/fr079.log\" --out \"$d/$v\" --backend on --quiet --log-level warn; done; for v in t2 inline nocache; do cmp \"$d/a/trajectory.txt\" \"$d/$v/trajectory.txt\"; cmp \"$d/a/map.pgm\" \"$d/$v/map.pgm\"; cmp \"$d/a/graph.g2o\" \"$d/$v/graph.g2o\"; done; '${_eval}' relations \"$d/a/trajectory.txt\" '${SENSORNET_BENCHMARK_DIR}/fr079.relations' --min-used 100 --max-trans 0.1")
set_tests_properties(robot_node.backend_determinism PROPERTIES TIMEOUT 300)

# With the back end on the odometry the particle filter is not run (no
# frontend_trajectory.txt, stats.json says so, every scan still counted and placed);
# backend.run_front_end: true runs it alongside and writes its path, and the back end's
# answer stays the same bytes. graph.g2o holds a vertex per graph node and submap, the
# first one fixed.
add_test(NAME robot_node.backend_front_end_switch
  COMMAND sh -c "set -e; d='${_out}/front-switch'; rm -rf \"$d\"; mkdir -p \"$d\"; gzip -dc '${SENSORNET_BENCHMARK_DIR}/fr079-raw.log.gz' | head -n 1500 > \"$d/fr079.log\"; printf 'backend:\\n  run_front_end: true\\n' > \"$d/run.yaml\"; '${_robot}' --carmen \"$d/fr079.log\" --out \"$d/alone\" --backend on --quiet --log-level warn; '${_robot}' --config \"$d/run.yaml\" --carmen \"$d/fr079.log\" --out \"$d/both\" --backend on --quiet --log-level warn; test ! -e \"$d/alone/frontend_trajectory.txt\"; test -s \"$d/both/frontend_trajectory.txt\"; grep -q '\"front_end_running\": false' \"$d/alone/stats.json\"; grep -q '\"front_end_running\": true' \"$d/both/stats.json\"; grep -q '\"steps\": 0,' \"$d/alone/stats.json\"; ! grep -q '\"steps\": 0,' \"$d/both/stats.json\"; n=$(grep -c '^FLASER' \"$d/fr079.log\"); test $(grep -o '\"scans\": [0-9]*' \"$d/alone/stats.json\" | grep -o '[0-9]*$') -eq $n; test $(wc -l < \"$d/alone/trajectory.txt\") -eq $n; cmp \"$d/alone/trajectory.txt\" \"$d/both/trajectory.txt\"; v=$(grep -c '^VERTEX_SE2' \"$d/alone/graph.g2o\"); nodes=$(grep -o '\"nodes\": [0-9]*' \"$d/alone/stats.json\" | grep -o '[0-9]*$'); submaps=$(grep -o '\"submaps\": [0-9]*' \"$d/alone/stats.json\" | grep -o '[0-9]*$'); test $v -eq $((nodes + submaps)); grep -q '^FIX 0$' \"$d/alone/graph.g2o\"")
set_tests_properties(robot_node.backend_front_end_switch PROPERTIES TIMEOUT 300)

sensornet_test(robot_node_options_test options_test.cpp)
target_link_libraries(robot_node_options_test PRIVATE sensornet_robot_node)
target_compile_definitions(robot_node_options_test PRIVATE SENSORNET_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config")

# Outputs of runs that do not end well (issue 17): a full disk at the final save (the
# full-disk shim preloaded), SIGTERM and SIGINT in the middle of a long log.
sensornet_test(robot_node_outputs_test robot_node_outputs_test.cpp)
target_link_libraries(robot_node_outputs_test PRIVATE sensornet_io sensornet_mapio
  nlohmann_json::nlohmann_json)
target_compile_definitions(robot_node_outputs_test PRIVATE
  SENSORNET_ROBOT_NODE="$<TARGET_FILE:robot_node>"
  SENSORNET_DATA_DIR="${SENSORNET_DATA_DIR}"
  SENSORNET_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/outputs_test"
  SENSORNET_FULL_DISK="$<TARGET_FILE:sensornet_full_disk>")
add_dependencies(robot_node_outputs_test robot_node sensornet_full_disk)
