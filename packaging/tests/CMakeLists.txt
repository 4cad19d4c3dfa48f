# Installing and packaging, tested as a user would (docs/install.md): install into a
# temporary prefix and build the example consumer against it; build the .deb files and
# read their contents and dependencies with dpkg-deb. Label: package.
add_test(NAME Package.InstallAndBuildTheExampleConsumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PM_MRPT_DATASETS})
add_test(NAME Package.DebianPackagesHoldTheToolsAndDeclareTheirDependencies
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_package_test.sh ${PROJECT_BINARY_DIR}
                 $<IF:$<BOOL:${PM_HAVE_ROS1}>,ros,no-ros>)
add_test(NAME Package.EveryPathAShippedConfigNamesResolves
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/config_paths_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Package.EveryPathAShippedConfigNamesResolves PROPERTIES LABELS package
                     TIMEOUT 300)
set_tests_properties(Package.InstallAndBuildTheExampleConsumer
                     Package.DebianPackagesHoldTheToolsAndDeclareTheirDependencies
                     PROPERTIES LABELS package TIMEOUT 600 RUN_SERIAL TRUE)
