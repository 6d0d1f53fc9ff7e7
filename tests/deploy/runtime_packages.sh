#!/usr/bin/env bash
# ctest deploy.runtime_packages: the runtime stage of deploy/docker/Dockerfile installs
# packages that exist in Debian (apt-cache show), and they cover every shared library
# the node binaries link directly (readelf NEEDED -> dpkg -S), apart from the C/C++
# runtime of the base image. Skipped (77) without apt-cache/dpkg (not Debian).
# usage: runtime_packages.sh SOURCE_DIR BINARY...
set -euo pipefail
SOURCE=$1
shift
DOCKERFILE=$SOURCE/deploy/docker/Dockerfile
if ! command -v apt-cache > /dev/null || ! command -v dpkg > /dev/null; then
  echo "runtime_packages: SKIPPED: apt-cache/dpkg not found (not a Debian system)"
  exit 77
fi
packages=$(sed -n '/# runtime-packages-begin/,/# runtime-packages-end/p' "$DOCKERFILE" \
  | grep -v '^#' | sed 's/ARG RUNTIME_PACKAGES=//; s/["\\]//g' | tr -s ' \n' '\n' | grep -v '^$')
[ -n "$packages" ] || { echo "runtime_packages: no package list between the markers in $DOCKERFILE" >&2; exit 1; }
fail=0
for p in $packages; do
  if apt-cache show "$p" > /dev/null 2>&1; then echo "ok      $p"; else echo "UNKNOWN $p (not in the apt sources)"; fail=1; fi
done
BASE="libc6 libstdc++6 libgcc-s1"
declare -A checked  # each library once (dpkg -S is slow)
for b in "$@"; do
  for lib in $(readelf -d "$b" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ -z "${checked[$lib]:-}" ] || continue
    checked[$lib]=1
    path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64|AArch64|64bit/ && !p {print $NF; p = 1}')
    [ -n "$path" ] || path=$(ldconfig -p | awk -v l="$lib" '$1 == l && !p {print $NF; p = 1}')
    owner=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | awk -F: 'NR == 1 {print $1}') || true
    [ -n "$owner" ] || owner=$(dpkg -S "$path" 2>/dev/null | awk -F: 'NR == 1 {print $1}') || true
    if [ -z "$owner" ]; then echo "$(basename "$b"): $lib: no Debian package owns it" >&2; fail=1; continue; fi
    case " $BASE ${packages//$'\n'/ } " in
      *" $owner "*) ;;
      *) echo "$(basename "$b"): links $lib from $owner, not in the Dockerfile's runtime list" >&2; fail=1 ;;
    esac
  done
done
[ $fail -eq 0 ] && echo "runtime_packages: $(echo "$packages" | wc -l) packages exist and cover: $(for b in "$@"; do basename "$b"; done | tr '\n' ' ')"
exit $fail
