# Installation of the service and Debian packaging.
#   cmake --install BUILD [--prefix /usr]   binaries (installed from their own folders), the
#                                           systemd units (pmcd, pmcd@, pmc-serve), the sysusers.d
#                                           file of their user, the example configuration,
#                                           the viewer (share/pmc/viewer)
#   cpack --config BUILD/CPackConfig.cmake  pmc_<version>_<arch>.deb (and a .tar.gz)
set(PMC_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where the systemd unit is installed (relative to the prefix, or absolute)")

# The units are written at install time, with that installation's paths (see install_unit.cmake).
foreach(unit pmcd.service pmcd@.service pmc-serve.service)
  install(CODE "
    set(PMC_UNIT_SOURCE \"${CMAKE_CURRENT_SOURCE_DIR}/${unit}\")
    set(PMC_UNIT_DIR \"${PMC_SYSTEMD_UNIT_DIR}\")
    set(PMC_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
    set(PMC_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")")
  install(SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/install_unit.cmake)
endforeach()
install(FILES pmcd.conf.example DESTINATION ${CMAKE_INSTALL_DOCDIR})
# pmcd's user and group; the Debian package's postinst creates them (deploy/debian/postinst).
install(FILES pmc.sysusers DESTINATION lib/sysusers.d RENAME pmc.conf)

include(${CMAKE_CURRENT_SOURCE_DIR}/packaging.cmake)
