# Installation of the service and Debian packaging.
#   cmake --install BUILD [--prefix /usr]   binaries (from their own folders), the systemd unit,
#                                           the example configuration
#   cpack --config BUILD/CPackConfig.cmake  pmc_<version>_<arch>.deb (and a .tar.gz)
#
# The unit names the installed pmcd and its config file; deploy/pmcd.service (what
# deploy/check-unit.sh verifies) is written for prefix /usr, and for another prefix the copy
# installed has those two paths rewritten.
set(PMC_SYSTEMD_UNIT_DIR "lib/systemd/system" CACHE STRING
    "Where the systemd unit is installed, relative to the prefix")

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/pmcd.service pmc_unit)
string(REPLACE "/usr/bin/pmcd" "${CMAKE_INSTALL_FULL_BINDIR}/pmcd" pmc_unit "${pmc_unit}")
string(REPLACE "/etc/pmc/" "${CMAKE_INSTALL_FULL_SYSCONFDIR}/pmc/" pmc_unit "${pmc_unit}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pmcd.service CONTENT "${pmc_unit}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/pmcd.service)

install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pmcd.service DESTINATION ${PMC_SYSTEMD_UNIT_DIR})
install(FILES pmcd.conf.example DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/pmc)
install(FILES pmcd.conf.example DESTINATION ${CMAKE_INSTALL_DOCDIR})

include(${CMAKE_CURRENT_SOURCE_DIR}/packaging.cmake)
