# The package others build on: an installed tree used through find_package(maglev), and the
# Debian package of `cpack -G DEB`.
add_test(NAME package.ConsumerBuildsAgainstInstall
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.ConsumerBuildsAgainstInstall PROPERTIES TIMEOUT 900
  PASS_REGULAR_EXPRESSION "consumer: OK")
find_program(MAGLEV_DPKG_DEB dpkg-deb)
if(MAGLEV_DPKG_DEB)
  add_test(NAME package.DebianPackageRunsVersion
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(package.DebianPackageRunsVersion PROPERTIES TIMEOUT 300 FIXTURES_SETUP maglev_debs)
  # lintian on those packages (skipped, exit 77, without lintian).
  add_test(NAME package.DebianPackageLintian
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lintian_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package.DebianPackageLintian PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED maglev_debs
    SKIP_RETURN_CODE 77 RESOURCE_LOCK maglev_install)
endif()
# Both install this build's files: never at the same time (the same scratch folder is not shared,
# but each reads every target's output).
set_tests_properties(package.ConsumerBuildsAgainstInstall PROPERTIES RESOURCE_LOCK maglev_install)
if(MAGLEV_DPKG_DEB)
  set_tests_properties(package.DebianPackageRunsVersion PROPERTIES RESOURCE_LOCK maglev_install)
endif()
# The bash completion generated from the CLI's --help (cmake/make_completion.sh).
add_test(NAME package.BashCompletion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh ${PROJECT_BINARY_DIR} $<TARGET_FILE:maglev>)
set_tests_properties(package.BashCompletion PROPERTIES PASS_REGULAR_EXPRESSION "completion_test: OK")
