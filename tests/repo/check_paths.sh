#!/usr/bin/env bash
# Fails when a tracked file names a path of one machine or a folder outside the repository:
# a clone must work on its own (data/README.md). Usage: check_paths.sh [REPO] (default: the
# repository this script is in). Prints every offending line as FILE:LINE:TEXT.
set -euo pipefail
repo=${1:-"$(cd "$(dirname "$0")/../.." && pwd)"}
cd "$repo"
git rev-parse --is-inside-work-tree > /dev/null 2>&1 || { echo "$repo: not a git work tree" >&2; exit 2; }

# Absolute paths of a machine: the workplace, home folders, a user's root, mounted disks.
# System paths a program may name on any Debian machine (/usr, /etc, /dev, /proc, /tmp,
# /opt/sensornet, /var/lib/sensornet, ...) are not one machine's own.
machine='(^|[^A-Za-z0-9_.~-])/(work|home|Users|root|mnt|media)/[A-Za-z0-9_.-]'
# A folder beside or above the repository: the shared data folder by name, or a path climbing
# out of the repository from one of the variables that name its root.
outside='(\.\./)+shared([^A-Za-z0-9_]|$)|(PROJECT_SOURCE_DIR|CMAKE_SOURCE_DIR|REPO|ROOT)\}?/\.\./'
# This script names the patterns themselves: the one file exempt.
self=':(exclude)tests/repo/check_paths.sh'

status=0
if git grep -n -I -E "$machine|$outside" -- . "$self"; then status=1; fi

# A relative path that climbs above the repository from the file's own folder (configs and
# scripts resolve paths against it): a run of more "../" than the folder is deep.
if git grep -n -I -E '(\.\./){2,}' -- . "$self" | awk '
    { file = $0; sub(/:.*/, "", file); depth = gsub(/\//, "/", file)
      line = $0; longest = 0
      while (match(line, /(\.\.\/)+/)) { if (RLENGTH / 3 > longest) longest = RLENGTH / 3
                                         line = substr(line, RSTART + RLENGTH) }
      if (longest > depth) { print $0 "  (climbs " longest " levels from a folder " depth " deep)"; bad = 1 } }
    END { exit bad ? 0 : 1 }'; then
  status=1
fi

if [ "$status" -ne 0 ]; then
  echo "check_paths: the lines above name a path outside the repository or of one machine" >&2
else
  echo "check_paths: $(git ls-files | wc -l) tracked files, none names a path outside the repository"
fi
exit "$status"
