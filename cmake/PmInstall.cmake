# Installing and packaging (docs/install.md): tools into bin/, configs into
# share/pm-localize/configs, libraries and public headers, a CMake package with the
# exported pm:: targets, the systemd unit of pm-robot, and the Debian packages (CPack).

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pm_localize)
set(PM_INSTALL_CONFIGDIR ${CMAKE_INSTALL_DATADIR}/pm-localize/configs)

install(EXPORT pm_localizeTargets NAMESPACE pm:: DESTINATION ${PM_INSTALL_CMAKEDIR}
        COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pm_localizeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/pm_localizeConfig.cmake INSTALL_DESTINATION ${PM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pm_localizeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pm_localizeConfig.cmake
              ${PROJECT_BINARY_DIR}/pm_localizeConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/PmDependencies.cmake
        DESTINATION ${PM_INSTALL_CMAKEDIR} COMPONENT dev)

# Every config except the three pm-robot replay examples: they replay a log the source
# tree's workspace has (../shared/datasets, a simulated run made there) into a map built
# there, by paths relative to configs/, which name nothing in an installed tree
# (packaging/tests/config_paths_test.sh checks both trees).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${PM_INSTALL_CONFIGDIR}
        COMPONENT runtime FILES_MATCHING PATTERN "*.ini"
        PATTERN "robot-replay.ini" EXCLUDE PATTERN "robot-robvigil.ini" EXCLUDE
        PATTERN "robot-msl.ini" EXCLUDE)

# The on-robot program as a service: installed, not enabled (docs/robot.md).
# The unit names the installed binary, so it is written at install time, when the prefix
# (cmake --install --prefix P, or /usr inside the Debian package) is known.
install(CODE "
  set(PM_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  configure_file(\"${PROJECT_SOURCE_DIR}/packaging/systemd/pm-robot.service.in\"
                 \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/pm-robot.service\"
                 @ONLY)
  message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system/pm-robot.service\")
" COMPONENT runtime)

# Debian packages: pm-localize (tools, configs, unit), pm-localize-dev (headers,
# static libraries, CMake package) and, with ROS 1, pm-localize-ros (the node). Runtime dependencies are read off the binaries by
# dpkg-shlibdeps, so they are exactly the Debian 12 libraries the tools link.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pm-localize)
set(CPACK_PACKAGE_VENDOR "pm-localize developers")
set(CPACK_PACKAGE_CONTACT "pm-localize developers <pm-localize@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Mobile robot self-localisation with Perfect Match (Pinto et al. 2013)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
# With Debian's ROS 1 (cmake/PmRos1.cmake), a third package: pm-localize-ros, the ROS node
# with its package.xml and launch file (install component `ros`). It depends on
# pm-localize for the configs its launch file names, and on roslaunch to start it; its
# ROS libraries are read off the node by dpkg-shlibdeps like the tools' libraries.
if(PM_HAVE_ROS1)
  list(APPEND CPACK_COMPONENTS_ALL ros)
  set(CPACK_DEBIAN_ROS_PACKAGE_NAME pm-localize-ros)
  set(CPACK_DEBIAN_ROS_PACKAGE_DEPENDS "pm-localize (= ${PROJECT_VERSION}), python3-roslaunch")
  set(CPACK_COMPONENT_ROS_DESCRIPTION
      "pm_localize_node: Perfect Match localisation as a ROS 1 node in AMCL's place")
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME pm-localize)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME pm-localize-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_ARCHITECTURE amd64)
# The -dev package carries static libraries: a consumer links MRPT, OpenCV, OctoMap,
# Ceres and libusb itself, so it needs their development packages.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "pm-localize (= ${PROJECT_VERSION}), libeigen3-dev, libmrpt-dev (>= 1:2.5), libopencv-dev (>= 4.6), liboctomap-dev, libceres-dev (>= 2.1), libusb-1.0-0-dev, libsqlite3-dev, libzstd-dev, liblz4-dev, zlib1g-dev, libbz2-dev, libssl-dev")
include(CPack)
