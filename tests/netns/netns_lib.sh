# Shared by the namespace tests (two_host_test.sh, loss_repair_test.sh). Source it.

# netns_remove NS TAG: kills every process still in network namespace NS (whatever runs in
# a namespace a test made is the test's), then deletes NS; says so, as TAG, if it cannot.
netns_remove() {
  local ns="$1" tag="$2" pid
  ip netns pids "$ns" 2>/dev/null | while read -r pid; do kill -KILL "$pid" 2>/dev/null || true; done
  ip netns del "$ns" 2>/dev/null || echo "$tag: could not delete namespace $ns" >&2
}
