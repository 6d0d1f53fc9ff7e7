# Shared by the deploy tests' scripts (sourced; they run under set -euo pipefail).

# check DESCRIPTION COMMAND...: runs COMMAND; prints "ok: DESCRIPTION", or "FAILED: ..." and
# sets fail=1, so that one run reports every failed check, not only the first.
fail=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAILED: $what" >&2; fail=1; fi
}

# require_netns TEST: exits 77 (ctest's skip) naming why where network namespaces cannot be
# created here (not root, no CAP_SYS_ADMIN / CAP_NET_ADMIN, e.g. an unprivileged container):
# checked by trying `ip netns add`.
require_netns() {
  local probe=sn-probe-$$ err
  command -v ip > /dev/null || { echo "$1: SKIPPED: ip (iproute2) not found"; exit 77; }
  if ! err=$(ip netns add "$probe" 2>&1); then
    echo "$1: SKIPPED: cannot create a network namespace here (ip netns add: ${err:-failed}; needs root with CAP_SYS_ADMIN and CAP_NET_ADMIN)"
    exit 77
  fi
  ip netns del "$probe"
}
