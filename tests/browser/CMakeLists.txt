# The web view in a real browser (docs/webview.md): headless Chromium driven by python3-selenium
# opens teleop-monitor --http's page during a short pipeline run and saves a screenshot
# (build/tests/webview.png). Without Chromium, its driver or Selenium it exits 77: ctest
# reports it SKIPPED, never passed. Run alone with ctest -L browser.
# Debian's python3, which sees python3-selenium (another python3 first in PATH may not).
if(EXISTS /usr/bin/python3)
  set(debian_python3 /usr/bin/python3)
else()
  set(debian_python3 python3)
endif()
add_test(NAME browser_webview
  COMMAND ${debian_python3} ${CMAKE_CURRENT_SOURCE_DIR}/webview_browser_test.py ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_BINARY_DIR}/tests/webview.png)
set_tests_properties(browser_webview PROPERTIES
  LABELS browser
  SKIP_RETURN_CODE 77
  TIMEOUT 240
  # Six components at 100 Hz and a browser.
  PROCESSORS 2
  COST 60)
