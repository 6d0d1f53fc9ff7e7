#!/usr/bin/env bash
# Fails when a tracked C++ source is not formatted as .clang-format says (`make format`
# fixes it). Usage: check_format.sh [REPO]. Names every file and line that differs.
set -euo pipefail
repo=${1:-"$(cd "$(dirname "$0")/../.." && pwd)"}
cd "$repo"
command -v clang-format > /dev/null || { echo "check_format: clang-format is not installed" >&2; exit 2; }
mapfile -d '' files < <(git ls-files -z '*.cpp' '*.hpp' '*.h' '*.cc')
clang-format --dry-run -Werror "${files[@]}"
echo "check_format: ${#files[@]} sources formatted ($(clang-format --version))"
