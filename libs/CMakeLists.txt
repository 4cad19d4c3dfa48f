# Order follows the dependencies: core (Eigen only) first, then I/O, MRPT bridges and the
# tools. docs/architecture.md has the picture and the table.
set(PM_LIBS
  common      # Pose2D, PointCloud, angle helpers (header-only)
  field       # distance/gradient fields, METHOD §1
  match       # Perfect Match with RPROP, METHOD §2
  match_ceres # Ceres cross-check of the matcher
  sensors     # sensor-to-points stages, METHOD §5
  track       # Position Tracking: the EKF and the tracker, METHOD §3
  global      # Initial Position Computation, METHOD §4
  localize    # the Localizer state machine INITIALISING -> TRACKING -> LOST
  sim         # synthetic worlds and scans for tests, benchmarks and datasets/ (Eigen only)
  io          # files: INI config, TUM, compression, atomic output, progress bar, numbers
  carmen      # CARMEN logs (the Radish logs), whole or streamed
  cli         # the one command-line parser of the tools
  command     # what a running localiser can be told; pm-robot's keyed command datagram
  mapfile     # the .pmmap format
  plot        # PNG pictures: the map with overlays, line and bar charts (OpenCV)
  vision      # MSL omnidirectional vision: colour LUT, scan lines, mirror model (OpenCV)
  msl         # MSL files and tools: LUT files, camera stage (image -> points), pm-lut
  mapbuild    # map sources -> occupancy grid -> field (pm-map-build)
  sim_msl     # MSL simulator: omnidirectional images, odometry, compass -> rawlog (pm-simulate msl)
  mrpt_io     # MRPT rawlogs -> odometry/scan events
  rosbag      # ROS 1 / ROS 2 bags -> odometry/scan/compass events
  replay      # log sources: CARMEN logs, rawlogs and ROS bags -> events, one at a time
  evaluation  # errors against a reference, relations, the reference compass (a test aid)
  config      # the localiser's INI file -> every stage's params
  sensor_stage # the one sensor stage a config chooses (planar, tilting laser, MSL camera)
  sim_robvigil # RobVigil simulator: OctoMap building, tilting laser, people (pm-simulate)
  localize_tool # pm-localize: load inputs, replay loop, evaluate, write outputs
  devices     # pm-robot's sources and hardware: UDP, serial, USB, Dynamixel, MRPT lasers, cameras
  robot       # pm-robot: datagrams, the fixed-period loop over the Localizer, outputs
  ros1_node   # pm_localize_node's ROS 1 shell (only with Debian's ROS 1 packages)
)
foreach(lib IN LISTS PM_LIBS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/CMakeLists.txt)
    add_subdirectory(${lib})
  endif()
endforeach()
