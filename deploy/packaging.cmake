# CPack settings for the Debian package (and a plain tarball). The runtime libraries are named
# explicitly, as Debian 12 (bookworm) spells them (what `ldd` shows for pmc, pmc-get and pmcd:
# Draco's runtime is libdraco7 there; OpenMesh is not needed at run time); check with
# `apt-cache show NAME` when moving to another release. include(CPack) reads these variables, so it must come after them; it
# writes BUILD/CPackConfig.cmake, which `cpack --config` uses.
set(CPACK_PACKAGE_NAME "pmc")
set(CPACK_PACKAGE_VENDOR "pmc")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "pmc archives 3D polygon meshes as progressive streams: any prefix of a stream decodes to \
a coarser level of detail. Includes pmc (encode, decode, add, list, show, bench), pmc-get \
(fetch a mesh within a byte budget) and pmcd (a daemon that archives every mesh dropped into \
watched directories, with a systemd unit).")
set(CPACK_PACKAGE_CONTACT "pmc maintainers <pmc@localhost>")
set(CPACK_RESOURCE_FILE_README "${PROJECT_SOURCE_DIR}/README.md")
set(CPACK_GENERATOR "DEB;TGZ")
set(CPACK_SOURCE_GENERATOR "")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # pmc_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION "graphics")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, libtbb12, libsqlite3-0, libspdlog1.10, \
libfmt9, libdraco7, libxxhash0")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "systemd")
# postinst creates pmcd's user and group from sysusers.d/pmc.conf.
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${CMAKE_CURRENT_LIST_DIR}/debian/postinst")

include(CPack)
