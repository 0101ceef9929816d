# The live map's page (served by trackd, daemon/publish/web.c): plain HTML, CSS and
# JavaScript, no build step. trackd finds it at <prefix>/share/trackd/www next to its own
# binary, or here in the source tree when run from a build directory.
install(FILES www/index.html www/app.js www/style.css DESTINATION ${CMAKE_INSTALL_DATADIR}/trackd/www COMPONENT trackd)
