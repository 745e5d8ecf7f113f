# systemd units, sysusers.d entry and udev rules, installed where systemd and udev read them.
# DESTDIR-aware (cmake --install . --prefix /usr, DESTDIR=...).
set(IMUD_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING "systemd system unit directory (relative to the prefix)")
set(IMUD_SYSUSERSDIR "lib/sysusers.d" CACHE STRING "sysusers.d directory (relative to the prefix)")
set(IMUD_UDEVRULESDIR "lib/udev/rules.d" CACHE STRING "udev rules directory (relative to the prefix)")

configure_file(imud.service.in ${CMAKE_CURRENT_BINARY_DIR}/imud.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imud.service imud.socket DESTINATION ${IMUD_SYSTEMD_UNITDIR})
install(FILES imud.sysusers DESTINATION ${IMUD_SYSUSERSDIR} RENAME imud.conf)
install(FILES imud.conf.example DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/imud RENAME imud.conf)

# Hotplug: udev hands known IMUs to imud through imud-device@.service (`imuctl hotplug add`).
configure_file(imud-device@.service.in ${CMAKE_CURRENT_BINARY_DIR}/imud-device@.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imud-device@.service DESTINATION ${IMUD_SYSTEMD_UNITDIR})
install(FILES 60-imud.rules 61-imud-hidraw.rules DESTINATION ${IMUD_UDEVRULESDIR})
