# The front end alone on the SLAM benchmark (docs/benchmarks.md): FastSLAM with every scan
# tracked against the best map between filter steps, and a heading window searched
# before each climb (wheels that slip in a turn misreport a scan-to-scan heading by up
# to ~10 deg). One file for both raw logs; the heading window helps FR079 only and breaks
# intel-noisy (docs/benchmarks.md), so it is not robot.yaml's default.
slam:
  track_scans: true
  matcher:
    angular_search: 0.15
