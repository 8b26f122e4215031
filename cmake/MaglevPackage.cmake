# `cpack -G DEB` (from the build folder): one Debian package of the `maglev` CLI, the static
# libraries, their public headers and maglevConfig.cmake. The run-time dependencies of the
# executable come from dpkg-shlibdeps; gnuplot-nox draws the report's plots (a run-time tool),
# and the headers' own dependencies are listed for the libraries' consumers.
set(CPACK_PACKAGE_NAME maglev)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "maglev maintainers <maglev@example.org>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# Only the install component `maglev`: not the Python module (cmake --install --component python).
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};maglev;maglev;/")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox, libeigen3-dev, libboost-dev, libceres-dev, libnlopt-cxx-dev, libsundials-dev, libtomlplusplus-dev, nlohmann-json3-dev")
set(CPACK_GENERATOR DEB)
include(CPack)
