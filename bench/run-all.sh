#!/usr/bin/env bash
# Every benchmark, each printing its figures against a baseline measured in the same
# run (docs/benchmarks.md records them). `make bench` calls this.
#   bench/run-all.sh BUILD_DIR
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
./deploy/install-bench-deps.sh
cmake -S . -B "$BUILD" > /dev/null   # MRPT is found now: the SLAM comparison gets built
cmake --build "$BUILD"
echo "== DDS latency and throughput vs ddsperf"
"$BUILD/bench/sensornet-dds-bench"
echo "== DDS Security cost: off / authentication only / encryption, each vendor"
"$BUILD/bench/sensornet-dds-bench" --security
bench/dds/security_cpu.sh "$BUILD" 30
echo "== recording: re-encoding each sample vs writing its bytes"
"$BUILD/bench/record/sensornet-record-bench"
echo "== local map update per scan vs the naive insert"
"$BUILD/bench/mapping/mapping_update_bench"
echo "== FastSLAM vs MRPT rbpf-slam on the three CARMEN logs"
bench/slam/run_slam_comparison.sh "$BUILD" --runs 5
echo "== 2D ICP vs PCL ICP / point-to-plane ICP / GICP on the csm protocol"
if [ -x "$BUILD/bench/registration/sensornet-icp-bench" ]; then
  "$BUILD/bench/registration/sensornet-icp-bench"   # every scan x 10 trials (--trials 100: full)
else
  echo "skipped: PCL not found (deploy/install-deps.sh installs libpcl-dev)"
fi
echo "== whole registration of one sensor (global search + ICP + refinement) vs the 20 ms target"
"$BUILD/bench/registration/sensornet-registration-bench"   # 20 sensors x 3 rounds, every backend built
echo "== fusion_server scenarios (i) rooms-loop and (ii) intel-20, end to end"
bench/scenario/run_scenarios.sh "$BUILD" --against-world
