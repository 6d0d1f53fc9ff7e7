# Sourced by the install scripts: apt_install_missing NAME PACKAGE... installs what is
# missing, non-interactively; when everything is present it only runs dpkg-query.
apt_install_missing() {
  local name=$1
  shift
  local missing=()
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "$name: all $# packages present"
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "$name: missing packages (${missing[*]}); run as root" >&2
    return 1
  fi
  echo "$name: installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "$name: done"
}
