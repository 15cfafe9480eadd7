#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Install the Debian packages Vigil needs, only those that are missing.
# Quiet and fast (one dpkg query per package) when everything is present.
#   tools/scripts/bootstrap.sh            everything (host, target, harness, plots)
#   tools/scripts/bootstrap.sh host       only what `make test` on the host needs
#   tools/scripts/bootstrap.sh install    make install and test-install: host, target
#                                 and harness, with cmake and pkg-config
#   tools/scripts/bootstrap.sh spy        lcm-spy with the Vigil types (make spy, test-spy):
#                                 Java LCM, a JDK, Xvfb and the screenshot/OCR check
#   tools/scripts/bootstrap.sh browser    headless Chromium and zlib for the replay.html test
#                                 (tests/sim/test_replay.sh), with a font for its text
set -eu

host_pkgs="build-essential libcmocka-dev"
target_pkgs="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
# gnuplot-nox holds the pngcairo, pdfcairo and svg terminals of the figures;
# strace kills runs at each step of publishing (tests/sim/test_publish.sh);
# libxml2-utils the xmllint that the figure tests parse the SVGs with;
# python3 runs the independent MAVLink of tests/sim/test_mav_py.sh
sim_pkgs="liblcm-dev liblcm-bin gnuplot-nox iproute2 libxml2-utils strace python3"
dev_pkgs="clang libclang-rt-14-dev valgrind"
# make test-install builds a consumer through pkg-config and CMake
install_pkgs="cmake pkg-config"
# make spy / test-spy only (not in "all": CI installs them through deps-spy)
# the replay test only (make test-sim installs them through deps-browser)
browser_pkgs="chromium fonts-dejavu-core zlib1g-dev"
spy_pkgs="liblcm-java libjchart2d-java default-jdk-headless default-jre xvfb x11-utils imagemagick tesseract-ocr tesseract-ocr-eng"

case "${1:-all}" in
  host) want="$host_pkgs" ;;
  target) want="$host_pkgs $target_pkgs" ;;
  sim) want="$host_pkgs $sim_pkgs" ;;
  all) want="$host_pkgs $target_pkgs $sim_pkgs $dev_pkgs $install_pkgs" ;;
  install) want="$host_pkgs $target_pkgs $sim_pkgs $install_pkgs" ;;
  spy) want="$host_pkgs $sim_pkgs $spy_pkgs" ;;
  browser) want="$host_pkgs $sim_pkgs $browser_pkgs" ;;
  *) echo "bootstrap: unknown set '$1' (host, target, sim, install, all, spy, browser)" >&2; exit 2 ;;
esac

find_missing() {
  missing=""
  for p in $want; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
  done
}
find_missing
[ -z "$missing" ] && exit 0
# make -j runs several of these at once: one installs, the others wait for
# it and then look again (apt refuses a second concurrent run).
if command -v flock >/dev/null 2>&1; then
  exec 9>"${TMPDIR:-/tmp}/vigil-bootstrap.lock"
  flock 9
  find_missing
  [ -z "$missing" ] && exit 0
fi

echo "bootstrap: installing$missing" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq >/dev/null
# shellcheck disable=SC2086
$sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
