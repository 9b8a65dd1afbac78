# What `cmake --install` puts where, and the Debian package `cpack -G DEB` makes of it
# (deploy/README.md). The binary carries its schemas compiled in; the installed copies are for
# users and tools (editors, validators).
include(GNUInstallDirs)

install(TARGETS brisance RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY schemas/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brisance/schemas)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/brisance/examples)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
foreach(f LICENSE CITATION.cff)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${f})
    install(FILES ${f} DESTINATION ${CMAKE_INSTALL_DOCDIR})
  endif()
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/docs)
  install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
endif()
install(FILES deploy/README.md deploy/Containerfile DESTINATION ${CMAKE_INSTALL_DOCDIR}/deploy)
install(DIRECTORY deploy/slurm/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/deploy/slurm)
# Relative to the prefix: /usr/lib/systemd/system and /usr/lib/sysusers.d in the package.
install(FILES deploy/brisance.service DESTINATION lib/systemd/system)
install(FILES deploy/brisance.sysusers DESTINATION lib/sysusers.d RENAME brisance.conf)

set(CPACK_PACKAGE_NAME brisance)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "brisance developers <brisance@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Blast fracture of rock with the HiDEM beam-lattice DEM, fragment size fits, job service")
set(CPACK_PACKAGE_DESCRIPTION
    "brisance simulates blast fracture of rock and mortar with the HiDEM beam-lattice discrete element\n\
method, fits fragment size distributions, and serves simulation jobs over HTTP (local child\n\
processes or Slurm). Includes a systemd unit (brisance.service), job schemas and examples.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Run-time libraries from the binary itself (dpkg-shlibdeps), so Depends matches the build.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "slurm-client, openmpi-bin")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/deploy/debian/postinst ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
    ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
