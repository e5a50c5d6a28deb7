# Two hosts on one machine: network namespaces joined by a veth pair, the deploy scripts'
# operator and robot roles in them (two_host_test.sh says what it checks). Needs root and
# iproute2; elsewhere it exits 77 and ctest reports it SKIPPED, never passed.
# Registered from tests/CMakeLists.txt with add_subdirectory(netns); run alone with
# ctest -L netns.
add_test(NAME netns_two_hosts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(netns_two_hosts PROPERTIES
  LABELS netns
  SKIP_RETURN_CODE 77
  TIMEOUT 150
  # Seven processes with 100 Hz streams and a latency check: do not share the CPUs with
  # other tests under ctest -j.
  PROCESSORS 2
  # First in ctest -j's order, alone, before the rest share the cores.
  COST 10000)


# Reliability on a lossy link: an nftables rule in a namespace drops 3 % of UDP datagrams
# while one command hop runs at 1 kHz over default.xml, then over the same file made
# best-effort; the reliable run may lose a tenth of that at most (loss_repair_test.sh). Needs root, iproute2 and nft (Debian nftables); elsewhere SKIPPED.
add_test(NAME netns_loss_repair
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/loss_repair_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(netns_loss_repair PROPERTIES
  LABELS netns
  SKIP_RETURN_CODE 77
  TIMEOUT 90
  # Two 1 kHz processes whose repairs must finish within the history's 20 ms: not beside
  # other tests under ctest -j.
  PROCESSORS 2)
