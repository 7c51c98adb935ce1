# The web view and the CSV / ParaView exports end to end: a live demcal-server with a token, the
# smallest real jobs, Python's csv module and VTK (Debian python3-vtk9, so /usr/bin/python3), and
# the browser test (headless Debian chromium driven by playwright-core, npm-installed into the
# build tree on first run). Screenshots: <build>/tests/web/screens/.
add_test(NAME web_live
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web_live.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(web_live PROPERTIES LABELS integration TIMEOUT 1200)
