# Shared by the top-level scripts: environment, dependency installation and the build. Source it, do not run it.
# shellcheck shell=bash

AY_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
AY_BUILD="${AY_BUILD:-$AY_ROOT/build}"
# Debian's python3 has catkin_pkg/rospkg; another python3 first on PATH (pyenv, conda) does not.
export PATH="/usr/bin:$PATH"

ay_log() { printf '\033[1m[active_yoke]\033[0m %s\n' "$*"; }
ay_die() { printf '[active_yoke] ERROR: %s\n' "$*" >&2; exit 1; }

ay_os() { . /etc/os-release; echo "${ID}:${VERSION_CODENAME:-$VERSION_ID}"; }

# Packages by platform. Debian 12 ships ROS 1 itself; Ubuntu 20.04 takes ROS Noetic from the ROS apt repository.
ay_packages() {
  case "$(ay_os)" in
    debian:bookworm|debian:*)
      echo ros-base-dev catkin libroscpp-dev libtf2-ros-dev libdynamic-reconfigure-config-init-mutex-dev \
        python3-dynamic-reconfigure libnodeletlib-dev libnodeletlib-tools libnodelet-dev python3-nodelet \
        libdiagnostic-updater-dev python3-rostest librostest-dev rosbash python3-rosbag librosbag-dev \
        librosbag-storage-dev libtopic-tools-dev \
        ros-robot-state-publisher rviz libstd-srvs-dev python3-std-srvs libsensor-msgs-dev python3-sensor-msgs \
        libdiagnostic-msgs-dev python3-diagnostic-msgs python3-tf2-ros python3-rospy python3-roslaunch \
        python3-rosnode python3-rostopic python3-rosservice python3-rosparam python3-catkin-pkg \
        libeigen3-dev libgtest-dev libgmock-dev libnlopt-cxx-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev \
        libceres-dev libfftw3-dev \
        libbenchmark-dev python3-matplotlib python3-numpy python3-yaml python3-can cmake g++ make \
        libwebsocketpp-dev libasio-dev libtinyxml2-dev
      echo nodejs chromium  # the console's bundle and its browser tests (web/, test/web/; npm: ay_install_deps)
      echo catkin-lint  # scripts/test.sh's catkin_lint check
      ;;
    ubuntu:focal)
      echo ros-noetic-ros-base ros-noetic-dynamic-reconfigure ros-noetic-nodelet ros-noetic-diagnostic-updater \
        ros-noetic-tf2-ros ros-noetic-robot-state-publisher ros-noetic-rviz ros-noetic-rostest ros-noetic-rosbag \
        ros-noetic-rosbag-storage ros-noetic-topic-tools \
        ros-noetic-std-srvs ros-noetic-sensor-msgs ros-noetic-diagnostic-msgs \
        libeigen3-dev libgtest-dev libgmock-dev libnlopt-cxx-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev \
        libceres-dev libfftw3-dev \
        libbenchmark-dev python3-matplotlib python3-numpy python3-yaml python3-can cmake g++ make \
        libwebsocketpp-dev libasio-dev libtinyxml2-dev
      # focal's nodejs is 10 (the console's npm packages need 18: its tests are skipped there, ay_web_deps) and its
      # chromium-browser a snap stub that does not install in a container: no chromium here.
      echo nodejs npm
      echo python3-catkin-lint  # scripts/test.sh's catkin_lint check (ROS apt repository)
      ;;
    *) ay_die "unsupported platform $(ay_os): use Debian 12 or Ubuntu 20.04 + ROS Noetic (see README)";;
  esac
}

# Installs only what is missing, so a machine that has everything needs no network and no root.
ay_install_deps() {
  local missing=()
  for p in $(ay_packages); do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  # Debian's nodejs comes without npm (the package npm), NodeSource's bundles it: ask for the command, not a package.
  command -v npm >/dev/null || [[ " ${missing[*]} " == *" npm "* ]] || missing+=(npm)
  if [ ${#missing[@]} -eq 0 ]; then ay_log "all system packages present"; return 0; fi
  if [ "$(ay_os)" = "ubuntu:focal" ] && ! ls /etc/apt/sources.list.d/ 2>/dev/null | grep -qi ros; then
    ay_die "ROS Noetic apt repository not configured: follow http://wiki.ros.org/noetic/Installation/Ubuntu step 1.2-1.3, then rerun"
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  ay_log "installing ${#missing[@]} packages: ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

ay_ros_env() {
  # Ubuntu + Noetic: /opt/ros/noetic; Debian: ROS is in /usr and needs no setup file.
  if [ -f /opt/ros/noetic/setup.bash ]; then
    # shellcheck disable=SC1091
    set +u; source /opt/ros/noetic/setup.bash; set -u 2>/dev/null || true
  fi
}

ay_build() {
  ay_ros_env
  local cache="$AY_BUILD/CMakeCache.txt"
  # A cache configured with another interpreter must be deleted, not patched.
  if [ -f "$cache" ] && ! grep -q '^PYTHON_EXECUTABLE:[A-Z]*=/usr/bin/python3$' "$cache"; then
    ay_log "removing $AY_BUILD (configured with another python)"; rm -rf "$AY_BUILD"
  fi
  ay_log "configuring and building in $AY_BUILD"
  # ccache when it is there (a machine that builds often); CI on a new machine builds cold either way.
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$AY_ROOT" -B "$AY_BUILD" -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "${launcher[@]}" >/dev/null
  # catkin caches the test environment (catkin_generated/setup_cached.sh, which `make run_tests` runs every test in)
  # at configure time, before the first configure has made the devel space: on a fresh clone it holds no devel
  # PYTHONPATH and LD_LIBRARY_PATH (empty on Debian), and a test node importing active_yoke.msg fails with "No module named
  # 'active_yoke'". A second configure sees the devel space.
  if ! grep -q "^export PYTHONPATH=.*$AY_BUILD/devel/lib/python3/dist-packages" \
      "$AY_BUILD/catkin_generated/setup_cached.sh" 2>/dev/null; then
    cmake "$AY_BUILD" >/dev/null
  fi
  local log="$AY_BUILD/build.log"
  if ! make -C "$AY_BUILD" -j"$(nproc)" --no-print-directory all tests >"$log" 2>&1; then
    grep -E 'error|Error' "$log" | head -40 >&2
    ay_die "build failed (full log: $log)"
  fi
  ay_log "build done ($(grep -c 'warning:' "$log" || true) compiler warnings, log: $log)"
}

ay_devel_env() {
  # shellcheck disable=SC1091
  set +u; source "$AY_BUILD/devel/setup.bash"; set -u 2>/dev/null || true
}

# The console's npm packages (web/package-lock.json) and its bundle web/dist (npm ci runs web/build.mjs), for the
# page and test/web/. Skipped (the browser tests then skip themselves) where node is older than 18 (Ubuntu focal).
# No browser download: the tests drive the system's chromium.
ay_web_deps() {
  local major
  major="$(node --version 2>/dev/null | sed 's/^v\([0-9]*\).*/\1/')"
  if [ -z "$major" ] || [ "$major" -lt 18 ]; then
    ay_log "node ${major:-missing} (< 18): no npm packages for the console, its browser tests will be skipped"; return 0
  fi
  local web="$AY_ROOT/web"
  if [ -f "$web/dist/console.js" ] && [ "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ]; then
    ay_log "console npm packages up to date (web/node_modules)"
    # The bundle of this checkout, not of the one npm ci ran in (the build's console_bundle target does the same).
    if [ -n "$(find "$web/src" "$web/build.mjs" -newer "$web/dist/console.js" -print -quit)" ]; then
      ay_log "web/src changed since the bundle was built: node build.mjs"
      (cd "$web" && node build.mjs) || ay_die "node build.mjs in $web failed"
    fi
    return 0
  fi
  ay_log "npm ci in web/ (the console's packages, pinned by web/package-lock.json)"
  (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund >/dev/null) \
    || ay_die "npm ci in $web failed"
}
