# Installation (`cmake --install build --prefix P`), the CMake package hapsimConfig.cmake and the
# Debian package (`cpack -G DEB` in the build folder). docs/install.md has the layout.
#
# P/bin/hapsim finds its data in P/share/hapsim (apps/hapsim/assets.h). The libraries are
# static; their headers go to P/include/hapsim/{core,planner,engine,scenarios}, included as
# "planner/hap.h". find_package(hapsim COMPONENTS planner) needs Eigen only (and gives hapsim::core,
# which the planner links).

include(CMakePackageConfigHelpers)

set(HAPSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hapsim)
set(HAPSIM_DATA_DIR ${CMAKE_INSTALL_DATADIR}/hapsim)

set_target_properties(hapsim_core PROPERTIES EXPORT_NAME core)
set_target_properties(hapsim_planner PROPERTIES EXPORT_NAME planner)
set_target_properties(hapsim_bullet PROPERTIES EXPORT_NAME bullet)
set_target_properties(hapsim_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(hapsim_scenarios PROPERTIES EXPORT_NAME scenarios)

# one export set per component, so that the planner's users need nothing beyond Eigen
install(TARGETS hapsim_core EXPORT hapsimCoreTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS hapsim_planner EXPORT hapsimPlannerTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS hapsim_bullet hapsim_engine EXPORT hapsimEngineTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS hapsim_scenarios EXPORT hapsimScenariosTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
foreach(part Core Planner Engine Scenarios)
  install(EXPORT hapsim${part}Targets NAMESPACE hapsim:: DESTINATION ${HAPSIM_CMAKE_DIR}
          COMPONENT dev)
endforeach()
foreach(dir core planner engine scenarios)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hapsim/${dir} COMPONENT dev
          FILES_MATCHING PATTERN "*.h" PATTERN hazards EXCLUDE
          PATTERN lib EXCLUDE)
endforeach()

configure_package_config_file(cmake/hapsimConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/hapsimConfig.cmake
                              INSTALL_DESTINATION ${HAPSIM_CMAKE_DIR})
# 0.x: a minor version may change the API
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hapsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hapsimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hapsimConfigVersion.cmake
        DESTINATION ${HAPSIM_CMAKE_DIR} COMPONENT dev)

# the tool and what it reads: terrains, scenario scripts (with their lib/ and hazards/), docs
install(TARGETS hapsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)
install(DIRECTORY assets/ DESTINATION ${HAPSIM_DATA_DIR}/assets COMPONENT tool)
install(DIRECTORY scenarios/ DESTINATION ${HAPSIM_DATA_DIR}/scenarios COMPONENT tool
        FILES_MATCHING PATTERN "*.lua" PATTERN README.md PATTERN validation EXCLUDE)
install(DIRECTORY docs/ DESTINATION ${HAPSIM_DATA_DIR}/docs COMPONENT tool)
install(FILES README.md DESTINATION ${HAPSIM_DATA_DIR}/docs COMPONENT tool)

# Debian's per-package documents: the copyright file and a compressed changelog (Policy 12.5, 12.7)
set(HAPSIM_DEB_DOC ${CMAKE_CURRENT_BINARY_DIR}/deb-doc)
file(MAKE_DIRECTORY ${HAPSIM_DEB_DOC})
configure_file(packaging/changelog.in ${HAPSIM_DEB_DOC}/changelog @ONLY)
execute_process(COMMAND gzip -9nf ${HAPSIM_DEB_DOC}/changelog RESULT_VARIABLE gzip_status)
if(NOT gzip_status EQUAL 0)
  message(FATAL_ERROR "gzip failed on ${HAPSIM_DEB_DOC}/changelog")
endif()
install(FILES packaging/copyright ${HAPSIM_DEB_DOC}/changelog.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT tool)
configure_file(packaging/hapsim.1 ${HAPSIM_DEB_DOC}/hapsim.1 @ONLY)
execute_process(COMMAND gzip -9nf ${HAPSIM_DEB_DOC}/hapsim.1 RESULT_VARIABLE gzip_status)
if(NOT gzip_status EQUAL 0)
  message(FATAL_ERROR "gzip failed on ${HAPSIM_DEB_DOC}/hapsim.1")
endif()
install(FILES ${HAPSIM_DEB_DOC}/hapsim.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tool)

# cpack -G DEB: hapsim_<version>_<arch>.deb, installing under /usr
set(CPACK_PACKAGE_NAME hapsim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hapsim maintainers <maintainers@users.noreply.hapsim.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "simulator and planner for mapless navigation on uneven terrain")
# the extended description, in lines under 80 characters (Debian Policy 3.4.1)
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "The History-Aware Planner (HAP) driving a Bullet rigid-body skid-steer\n"
       "robot on terrain meshes and DEMs, sensed by a simulated LiDAR. Scenarios\n"
       "are Lua scripts; pictures are rendered headless with EGL. Ships the hapsim\n"
       "tool with its terrains, scenarios and docs, and the static libraries,\n"
       "headers and CMake package for find_package(hapsim).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL OFF)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# shared libraries from dpkg-shlibdeps; EGL's Mesa driver is loaded at run time (libglvnd), the
# font is read by path: both are named by hand
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri, fonts-dejavu-core")
# report plots and video.mp4 say what is missing without them
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox, ffmpeg")
# what find_package(hapsim) needs: Eigen for the planner, the rest for engine and scenarios
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libeigen3-dev, libbullet-dev, libassimp-dev, libembree-dev, libgdal-dev, libsleef-dev, liblua5.4-dev, nlohmann-json3-dev")
include(CPack)
