#!/usr/bin/env bash
# Installs what isokit needs on Debian 12, only what is missing. Idempotent and non-interactive;
# runs apt-get as root or through sudo. Usage: scripts/setup.sh [--test]  (--test adds test tools)
set -euo pipefail
cd "$(dirname "$0")/.."

build_pkgs=(build-essential cmake pkg-config zlib1g-dev libtbb-dev libopenmesh-dev libtinygltf-dev
  libdraco-dev libembree-dev libcli11-dev libstb-dev libmeshoptimizer-dev nlohmann-json3-dev catch2
  fonts-dejavu-core python3-dev pybind11-dev python3-pybind11)
test_pkgs=(libbenchmark-dev nodejs npm chromium blender python3 python3-vtk9 python3-skimage clang
  libclang-rt-14-dev python3-nibabel python3-numpy python3-pytest libopenmpi-dev openmpi-bin)

want=("${build_pkgs[@]}")
[ "${1:-}" = "--test" ] && want+=("${test_pkgs[@]}")

missing=()
for p in "${want[@]}"; do
  # A package counts as present when dpkg has it installed, or (for node/npm from other sources)
  # when its command is on PATH.
  if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then continue; fi
  case "$p" in
    nodejs) command -v node >/dev/null && continue ;;
    npm) command -v npm >/dev/null && continue ;;
    python3) command -v /usr/bin/python3 >/dev/null && continue ;;
  esac
  missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    if ! command -v sudo >/dev/null; then
      echo "setup: need root or sudo to install: ${missing[*]}" >&2
      exit 1
    fi
    SUDO="sudo -n"
  fi
  export DEBIAN_FRONTEND=noninteractive
  # Another install may hold the dpkg lock: wait for it rather than fail.
  apt_opts=(-q -o DPkg::Lock::Timeout=600)
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" update
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get "${apt_opts[@]}" install -y --no-install-recommends "${missing[@]}"
fi

# JavaScript test tools (glTF-Validator, draco3d, three.js, playwright-core), pinned by the lock file.
if [ "${1:-}" = "--test" ] && [ -f tests/js/package.json ]; then
  if [ ! -d tests/js/node_modules ] || [ tests/js/package-lock.json -nt tests/js/node_modules ]; then
    (cd tests/js && npm ci --no-audit --no-fund --loglevel=error)
    touch tests/js/node_modules
  fi
fi
