# `cpack -G DEB` (from the build folder): two Debian packages, one per install component
# (cmake/MaglevInstall.cmake):
#   maglev         the CLI; Depends: the run-time libraries it links (dpkg-shlibdeps: glog,
#                  SuiteSparse, LAPACK, NLopt, SUNDIALS CVODES, toml++; Ceres is linked
#                  statically) and gnuplot-nox, which draws the report's plots.
#   libmaglev-dev  the static libraries, public headers and maglevConfig.cmake; Depends: the
#                  -dev packages a consumer's find_package(maglev) and link need.
# Not packaged: the Python module (cmake --install --component python).
set(CPACK_PACKAGE_NAME maglev)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "maglev maintainers <maglev@example.org>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL maglev dev)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_STRIP_FILES ON)  # the CLI; CMake never strips static libraries

set(CPACK_DEBIAN_MAGLEV_PACKAGE_NAME maglev)
set(CPACK_DEBIAN_MAGLEV_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_MAGLEV_PACKAGE_DEPENDS "gnuplot-nox")
# Extended descriptions (lines of at most 78 columns); the synopsis of both is the project's
# description (CPack prepends CPACK_PACKAGE_DESCRIPTION_SUMMARY).
set(CPACK_COMPONENT_MAGLEV_DESCRIPTION "The maglev command line identifies the physical parameters of
magnetic-levitation rigs (Thomson's jumping ring, a tuned-LC suspension) from
measured traces with Ceres, designs their feedback gains with NLopt, plans
experiments and writes self-contained HTML reports.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libmaglev-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev, libboost-dev, libceres-dev, libnlopt-cxx-dev, libsundials-dev, libtomlplusplus-dev, nlohmann-json3-dev, libmatio-dev")
set(CPACK_COMPONENT_DEV_DESCRIPTION "Development files of maglev: the static libraries maglev::core,
::identify, ::design and ::reports, their public headers and the CMake
package for find_package(maglev).")

# A native package's changelog (lintian: no-changelog), gzip -n for a reproducible file.
string(TIMESTAMP MAGLEV_CHANGELOG_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)  # honours SOURCE_DATE_EPOCH
foreach(package maglev libmaglev-dev)
  set(dir ${PROJECT_BINARY_DIR}/package/${package})
  file(WRITE ${dir}/changelog "maglev (${PROJECT_VERSION}) unstable; urgency=medium

  * Release ${PROJECT_VERSION}.

 -- ${CPACK_PACKAGE_CONTACT}  ${MAGLEV_CHANGELOG_DATE}
")
  execute_process(COMMAND gzip -n -9 -f ${dir}/changelog)
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/package/maglev/changelog.gz DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/maglev
  COMPONENT maglev)
install(FILES ${PROJECT_BINARY_DIR}/package/libmaglev-dev/changelog.gz
  DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/libmaglev-dev COMPONENT dev)

set(CPACK_GENERATOR DEB)
include(CPack)
