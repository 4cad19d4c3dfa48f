# Order follows the dependencies: core (Eigen only) first, then I/O and MRPT bridges.
set(PM_LIBS
  common      # Pose2D, PointCloud, angle helpers (header-only)
  field       # distance/gradient fields, METHOD §1
  match       # Perfect Match with RPROP, METHOD §2
  match_ceres # Ceres cross-check of the matcher
  sensors     # sensor-to-points stages, METHOD §5
  track       # Position Tracking EKF, METHOD §3
  localize    # streaming localiser: odometry + scans -> poses (drives match + track)
  global      # Initial Position Computation (METHOD §4) and the tracking/lost state machine
  sim         # synthetic worlds and scans for tests, benchmarks and datasets/ (Eigen only)
  io          # files: CARMEN logs, INI config, TUM, atomic output, progress bar
  mapfile     # the .pmmap format
  plot        # PNG pictures: the map with overlays, line and bar charts (OpenCV)
  mapbuild    # map sources -> occupancy grid -> field (pm-map-build)
  mrpt_io     # MRPT rawlogs -> odometry/scan events
  sim_robvigil # RobVigil simulator: OctoMap building, tilting laser, people (pm-simulate)
  localize_tool # pm-localize: config, log replay, evaluation, the tool function
)
foreach(lib IN LISTS PM_LIBS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()
