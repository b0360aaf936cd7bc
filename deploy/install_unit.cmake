# Runs at install time (install(SCRIPT) in deploy/CMakeLists.txt), once per unit: writes the
# unit (pmcd.service, pmcd@.service, pmc-serve.service) with the paths of this installation, which are known only now (CPack installs with prefix /usr into a
# staging DESTDIR whatever the build's prefix was). The units are written for prefix /usr; for
# another prefix their pmcd, pmc, config and doc paths are rewritten.
# Inputs (set by install(CODE) just before): PMC_UNIT_SOURCE, PMC_UNIT_DIR, PMC_BINDIR,
# PMC_DOCDIR (the last three relative to the prefix, or absolute).
function(pmc_under_prefix out dir)
  if(IS_ABSOLUTE "${dir}")
    set(${out} "${dir}" PARENT_SCOPE)
  else()
    set(${out} "${CMAKE_INSTALL_PREFIX}/${dir}" PARENT_SCOPE)
  endif()
endfunction()

pmc_under_prefix(pmc_bindir "${PMC_BINDIR}")
pmc_under_prefix(pmc_docdir "${PMC_DOCDIR}")
pmc_under_prefix(pmc_unitdir "${PMC_UNIT_DIR}")
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(pmc_sysconfdir "/etc")  # the GNU rule for prefix /usr
else()
  set(pmc_sysconfdir "${CMAKE_INSTALL_PREFIX}/etc")
endif()

file(READ "${PMC_UNIT_SOURCE}" pmc_unit)
string(REPLACE "/usr/bin/pmcd" "${pmc_bindir}/pmcd" pmc_unit "${pmc_unit}")
string(REPLACE "/usr/bin/pmc " "${pmc_bindir}/pmc " pmc_unit "${pmc_unit}")
string(REPLACE "/etc/pmc/" "${pmc_sysconfdir}/pmc/" pmc_unit "${pmc_unit}")
string(REPLACE "/usr/share/doc/pmc/" "${pmc_docdir}/" pmc_unit "${pmc_unit}")

get_filename_component(pmc_unit_name "${PMC_UNIT_SOURCE}" NAME)
set(pmc_target "$ENV{DESTDIR}${pmc_unitdir}/${pmc_unit_name}")
message(STATUS "Installing: ${pmc_target}")
file(WRITE "${pmc_target}" "${pmc_unit}")
list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${pmc_unitdir}/${pmc_unit_name}")
