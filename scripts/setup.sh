#!/usr/bin/env bash
# Installs every system dependency of the BotLab stack from Debian 12 packages and checks the
# versions the build relies on. Idempotent: packages already present are not reinstalled, and
# apt is not touched at all when nothing is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  # build
  build-essential cmake ninja-build pkg-config git
  # the format check of the test command (scripts/check_format.sh, .clang-format)
  clang-format
  # messaging: LCM 1.3.1 (lcm-gen must match the headers), glib for lcm.pc
  liblcm-dev liblcm-bin libglib2.0-dev
  # math, vision, geometry
  libeigen3-dev libopencv-dev libccd-dev
  # least squares (scan matching, pose graph) and a thread pool (particle weights)
  libceres-dev libtbb-dev
  # gzip-compressed input logs (botlab-log import-carmen)
  zlib1g-dev
  # command lines, JSON, tests, benchmarks
  libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  # the robot configuration file (botlab robot --config robot.toml)
  libtomlplusplus-dev
  # plots of the experiments and figures (run with Debian's /usr/bin/python3)
  python3 python3-numpy python3-matplotlib
  # the Python environment of botlab/foxglove's tools (.venv/, below)
  python3-venv
  # botgui's window-mode tests run under a virtual X server (xvfb-run)
  xvfb xauth
  # RP2040 firmware cross build
  gcc-arm-none-eabi libnewlib-arm-none-eabi
)
# Node.js runs the processor-in-the-loop harness (rp2040js). A machine that already has node and
# npm (e.g. from NodeSource) keeps them; otherwise Debian's packages are installed.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=()
  if [[ $(id -u) -ne 0 ]]; then SUDO=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update -q
  "${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} Debian packages present"
fi

# Version checks: fail with a clear message rather than a confusing build error later.
fail() { echo "setup: $*" >&2; exit 1; }
version_ge() { [[ "$(printf '%s\n%s\n' "$2" "$1" | sort -V | head -n1)" == "$2" ]]; }

cmake_version=$(cmake --version | head -n1 | awk '{print $3}')
version_ge "$cmake_version" 3.25 || fail "cmake $cmake_version found, 3.25 or newer needed"
gcc_version=$(gcc -dumpfullversion)
version_ge "$gcc_version" 12 || fail "gcc $gcc_version found, 12 or newer needed (C++17 <charconv> floats)"
lcm_headers=$(pkg-config --modversion lcm) || fail "pkg-config cannot find lcm (is libglib2.0-dev installed?)"
lcm_gen=$(lcm-gen --version | awk '{print $2}')
[[ "$lcm_gen" == "$lcm_headers" ]] || fail "lcm-gen $lcm_gen does not match LCM headers $lcm_headers"
opencv_version=$(pkg-config --modversion opencv4) || fail "OpenCV 4 not found"
version_ge "$opencv_version" 4.5 || fail "OpenCV $opencv_version found, 4.5 or newer needed"
arm_version=$(arm-none-eabi-gcc -dumpversion) || fail "arm-none-eabi-gcc not found"
node_version=$(node --version | tr -d v)
version_ge "$node_version" 18 || fail "node $node_version found, 18 or newer needed for rp2040js"
echo "setup: cmake $cmake_version, gcc $gcc_version, LCM $lcm_headers, OpenCV $opencv_version," \
     "arm-none-eabi-gcc $arm_version, node $node_version: ok"

# The npm packages of the PIL harness and of the Foxglove client check, exactly as pinned by
# their lockfiles (reinstalled only when a lockfile changed since the last install).
for harness in tests/pil/harness tests/integration/foxglove/client; do
  if [[ -f "$harness/package-lock.json" ]]; then
    if [[ ! -f "$harness/node_modules/.package-lock.json" ||
          "$harness/package-lock.json" -nt "$harness/node_modules/.package-lock.json" ]]; then
      echo "setup: npm ci in $harness"
      npm ci --prefix "$harness" --no-audit --no-fund
    else
      echo "setup: $harness/node_modules matches its lockfile"
    fi
  fi
done

# botlab/foxglove's Python tools (the MCAP exporter: Foxglove's SDK and LCM's log reader; the
# tests' independent MCAP reader) and the scripts' (lizard, for check_function_length.sh),
# exactly as pinned, in .venv/ with Debian's Python (reinstalled only when the requirements
# changed since the last install).
requirements=(botlab/foxglove/requirements.txt scripts/requirements.txt)
if [[ ! -x .venv/bin/python || ! -f .venv/requirements.installed ]] ||
   ! cat "${requirements[@]}" | cmp -s - .venv/requirements.installed; then
  echo "setup: pip install -r ${requirements[*]} into .venv"
  /usr/bin/python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check "${requirements[@]/#/--requirement=}"
  cat "${requirements[@]}" > .venv/requirements.installed
else
  echo "setup: .venv matches ${requirements[*]}"
fi
