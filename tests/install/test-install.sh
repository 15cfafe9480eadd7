#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# make test-install: install into a fresh DESTDIR under $BUILD, check the
# installed copy against the tree, build and run the consumer program
# (tests/install/consumer.c) out of tree
#   1. pkg-config with plain cc (and arm-none-eabi-gcc with the installed
#      Cortex-M4F library, run on QEMU)
#   2. CMake find_package(vigil)
#   3. CMake pkg_check_modules(vigil)
#   4. the core cross-built for Cortex-M4F through firmware/vigil.mk
#   5. the same through CMake with tools/cmake/arm-none-eabi.cmake
# (4 and 5 run on QEMU mps2-an386), check that a consumer compiled with
# another limit than the installed library fails with an error naming the
# limit, that the root CMakeLists.txt installs make install's layout, and
# that make uninstall leaves nothing behind.
# Environment (from tools/mk/install.mk): BUILD MAKE CC ARM_CC PREFIX
# EXTRA_CFLAGS QEMU_RUN QEMU_TIMEOUT.
. tests/support/lib.sh
: "${MAKE:=make}" "${CC:=cc}" "${ARM_CC:=arm-none-eabi-gcc}" "${PREFIX:=/usr/local}"
: "${QEMU_TIMEOUT:=120}" "${PKG_CONFIG:=pkg-config}" "${CMAKE:=cmake}"
: "${QEMU_RUN:=qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -semihosting-config enable=on,target=native}"
TREE=$(pwd)
T=$TREE/$BUILD/test-install
DESTDIR=$T/root
ROOT=$DESTDIR$PREFIX
VERSION=$(awk '$1 == "#define" && $2 ~ /^VIGIL_VERSION_(MAJOR|MINOR|PATCH)$/ {
  v = v s $3; s = "." } END { print v }' include/vigil/version.h)
rm -rf "$T" && mkdir -p "$T"

# run NAME LOG COMMAND...: run quietly; on failure show the log's tail
run() {
  name=$1 log=$2; shift 2
  if "$@" > "$log" 2>&1; then return 0; fi
  bad "$name failed ($log):"; tail -n 15 "$log" | sed 's/^/    /'; return 1
}
# consumer_ok NAME OUTPUT: the consumer's output says it worked
consumer_ok() {
  if grep -q "^vigil $VERSION " "$2" && grep -q '^consumer: ok$' "$2"; then
    ok "$1: $(sed -n 's/^plan: //p' "$2")"
  else bad "$1: consumer output:"; sed 's/^/    /' "$2"; fi
}
# qemu ELF OUT: run an image on the emulated Cortex-M4
qemu() {
  # shellcheck disable=SC2086
  timeout "$QEMU_TIMEOUT" $QEMU_RUN -kernel "$1" < /dev/null > "$2" 2>&1
}

echo "make install refuses what it could not install faithfully"
# refused expect ARGS...: make install ARGS fails, says expect, writes nothing
refused() {
  want=$1; shift
  # (its own build folder: other EXTRA_CFLAGS would mark the main build stale)
  if $MAKE --no-print-directory install BUILD="$T/refused-build" DESTDIR="$T/refused" "$@" \
      > "$T/refused.log" 2>&1; then
    bad "make install $*: accepted"
  elif ! grep -q "$want" "$T/refused.log"; then
    bad "make install $*: refused without '$want':"; sed 's/^/    /' "$T/refused.log"
  elif [ -e "$T/refused" ]; then bad "make install $*: refused, but wrote into DESTDIR"
  else ok "make install $*: $(grep -m 1 "$want" "$T/refused.log" | cut -c1-90)"; fi
}
refused "is not an absolute path" PREFIX=relative/prefix
refused "may not hold white space" "PREFIX=/opt/my vigil"
refused "as -DVIGIL_NAME=VALUE words only" "EXTRA_CFLAGS=-D VIGIL_GRID_MAX_W=64"
refused "as -DVIGIL_NAME=VALUE words only" "EXTRA_CFLAGS=-include my_limits.h"
# a float limit away from its default cannot be pinned: its header is refused
if $MAKE --no-print-directory BUILD="$T/float" EXTRA_CFLAGS="-DVIGIL_BEACON_TOL_ABS=2e-3f" \
    "$T/float/install/include/vigil/limits_installed.h" > "$T/float.log" 2>&1; then
  bad "a library with VIGIL_BEACON_TOL_ABS=2e-3f was pinned"
elif grep -q "a float limit cannot be pinned" "$T/float.log"; then
  ok "VIGIL_BEACON_TOL_ABS=2e-3f: not pinned, the install refused"
else bad "float limit: refused without saying why:"; sed 's/^/    /' "$T/float.log"; fi

echo "make install DESTDIR=$DESTDIR PREFIX=$PREFIX"
run "make install" "$T/install.log" $MAKE --no-print-directory install DESTDIR="$DESTDIR" PREFIX="$PREFIX" ||
  { finish; exit 1; }
ok "$(tail -n 1 "$T/install.log" | sed 's/ (manifest.*//')"

echo "the installed copy against the tree"
n=0 diff=""
for h in include/vigil/*.h; do
  n=$((n + 1)); cmp -s "$h" "$ROOT/$h" || diff="$diff $h"
done
[ -z "$diff" ] && ok "$n public headers identical" || bad "headers differ or missing:$diff"
cmp -s "$BUILD/install/include/vigil/limits_installed.h" "$ROOT/include/vigil/limits_installed.h" &&
  ok "limits_installed.h: $(grep -c '^#error' "$ROOT/include/vigil/limits_installed.h") limits pinned" ||
  bad "limits_installed.h differs from $BUILD/install/include/vigil/limits_installed.h"
cmp -s "$BUILD/rel/libvigil.a" "$ROOT/lib/libvigil.a" &&
  ok "lib/libvigil.a is $BUILD/rel/libvigil.a ($(ar t "$ROOT/lib/libvigil.a" | wc -l) objects)" ||
  bad "lib/libvigil.a differs from $BUILD/rel/libvigil.a"
cmp -s "$BUILD/arm/libvigil.a" "$ROOT/lib/libvigil-cortex-m4f.a" &&
  ok "lib/libvigil-cortex-m4f.a is $BUILD/arm/libvigil.a" ||
  bad "lib/libvigil-cortex-m4f.a differs from $BUILD/arm/libvigil.a"
for p in vigil-sim vigil-node vigil-sweep vigil-replay vigil-mav; do
  v=$("$ROOT/bin/$p" --version 2>&1)
  [ "$v" = "$p $VERSION" ] && ok "bin/$p --version: $v" || bad "bin/$p --version: '$v'"
done
man=$ROOT/share/vigil/install-manifest.txt
(cd "$ROOT" && find . -type f | sed 's|^\./||' | grep -v '^share/vigil/install-manifest.txt$' | sort) > "$T/found"
sed -n 's/^f //p' "$man" | sort > "$T/listed"
cmp -s "$T/found" "$T/listed" && ok "the manifest lists every installed file ($(wc -l < "$T/listed"))" ||
  bad "installed files and manifest differ: $(diff "$T/found" "$T/listed" | tr '\n' ' ')"

# 1. pkg-config, plain cc. The .pc files are relocatable (their prefix is
# where they lie), so the copy staged under DESTDIR is used as it is.
export PKG_CONFIG_LIBDIR="$ROOT/lib/pkgconfig" PKG_CONFIG_PATH=""
echo "1. pkg-config + $CC"
mkdir -p "$T/pkgconfig"
v=$($PKG_CONFIG --modversion vigil 2>&1)
[ "$v" = "$VERSION" ] && ok "pkg-config --modversion vigil: $v" || bad "pkg-config --modversion vigil: '$v'"
flags=$($PKG_CONFIG --cflags --libs vigil)
# shellcheck disable=SC2086
if run "cc $flags" "$T/pkgconfig/build.log" \
    $CC -std=c99 -pedantic -Wall -Wextra -Werror tests/install/consumer.c $flags -o "$T/pkgconfig/consumer"; then
  "$T/pkgconfig/consumer" > "$T/pkgconfig/out" 2>&1
  consumer_ok "$CC $(echo "$flags" | sed "s|$DESTDIR|\$DESTDIR|g")" "$T/pkgconfig/out"
fi

echo "   another limit than the installed library's"
w=$(sed -n 's/.*(VIGIL_GRID_MAX_W) != (\([0-9]*\)).*/\1/p' "$ROOT/include/vigil/limits_installed.h" | head -1)
[ -n "$w" ] || bad "limits_installed.h pins no value of VIGIL_GRID_MAX_W"
other=64; [ "$w" = 64 ] && other=48
# shellcheck disable=SC2086
# (after the package's flags, which carry the library's value if it is not
# the default: the last -D wins)
if $CC -std=c99 -c tests/install/consumer.c $($PKG_CONFIG --cflags vigil) -DVIGIL_GRID_MAX_W=$other \
    -o "$T/pkgconfig/other.o" > "$T/pkgconfig/other.log" 2>&1; then
  bad "-DVIGIL_GRID_MAX_W=$other against a library built with $w compiled"
elif grep -q "error: .*VIGIL_GRID_MAX_W: the installed libvigil was built with $w" "$T/pkgconfig/other.log"; then
  ok "-DVIGIL_GRID_MAX_W=$other refused: $(grep -m 1 -o 'error: .*VIGIL_GRID_MAX_W[^"]*' "$T/pkgconfig/other.log" | cut -c1-90)..."
else bad "-DVIGIL_GRID_MAX_W=$other failed without naming the limit:"; sed 's/^/    /' "$T/pkgconfig/other.log"; fi

echo "   the installed Cortex-M4F library: vigil-cortex-m4f.pc with $ARM_CC"
r=firmware/target/runner
# shellcheck disable=SC2086
if run "$ARM_CC" "$T/pkgconfig/arm.log" $ARM_CC -std=c99 -Wall -Wextra -Werror -O2 \
    tests/install/consumer.c $r/startup.c $($PKG_CONFIG --cflags --libs vigil-cortex-m4f) \
    --specs=rdimon.specs -T$r/mps2.ld -Wl,--no-warn-rwx-segments -o "$T/pkgconfig/consumer.elf"; then
  qemu "$T/pkgconfig/consumer.elf" "$T/pkgconfig/arm.out"
  consumer_ok "consumer.elf with lib/libvigil-cortex-m4f.a on QEMU mps2-an386" "$T/pkgconfig/arm.out"
fi

# cmake_consumer NAME DIR ARGS...: configure, build and (host) run
cmake_consumer() {
  name=$1 dir=$2; shift 2
  run "$name: cmake" "$dir.configure.log" $CMAKE -S tests/install -B "$dir" "$@" || return 1
  run "$name: build" "$dir.build.log" $CMAKE --build "$dir" -j 2 || return 1
}
echo "2. CMake find_package(vigil)"
if cmake_consumer "find_package" "$T/cmake-config" -DVIGIL_VIA=config -DCMAKE_PREFIX_PATH="$ROOT"; then
  "$T/cmake-config/consumer" > "$T/cmake-config/out" 2>&1
  consumer_ok "vigil::vigil ($(sed -n 's/^-- vigil [0-9.]* from //p' "$T/cmake-config.configure.log" | sed "s|$T/||"))" \
    "$T/cmake-config/out"
fi
echo "3. CMake pkg_check_modules(vigil)"
if cmake_consumer "pkg_check_modules" "$T/cmake-pc" -DVIGIL_VIA=pkg-config; then
  "$T/cmake-pc/consumer" > "$T/cmake-pc/out" 2>&1
  consumer_ok "PkgConfig::VIGIL" "$T/cmake-pc/out"
fi
unset PKG_CONFIG_LIBDIR PKG_CONFIG_PATH PKG_CONFIG_SYSROOT_DIR

echo "4. Cortex-M4F, the core from source through firmware/vigil.mk"
mkdir -p "$T/mk-arm"
if run "make -f cross.mk" "$T/mk-arm.build.log" \
    $MAKE --no-print-directory -C "$T/mk-arm" -j 2 -f "$TREE/tests/install/cross.mk" VIGIL="$TREE" ARM_CC="$ARM_CC"; then
  qemu "$T/mk-arm/consumer.elf" "$T/mk-arm/out"
  consumer_ok "consumer.elf on QEMU mps2-an386 ($(grep -c '^obj/\|-c ' "$T/mk-arm.build.log") objects compiled)" "$T/mk-arm/out"
fi
echo "5. Cortex-M4F, the core from source through CMake (tools/cmake/arm-none-eabi.cmake)"
if cmake_consumer "cmake arm-none-eabi" "$T/cmake-arm" -DVIGIL_VIA=source -DVIGIL_SOURCE_DIR="$TREE" \
    -DCMAKE_TOOLCHAIN_FILE="$TREE/tools/cmake/arm-none-eabi.cmake" -DCMAKE_BUILD_TYPE=MinSizeRel \
    -DVIGIL_ARM_PREFIX="${ARM_CC%gcc}"; then
  qemu "$T/cmake-arm/consumer.elf" "$T/cmake-arm/out"
  consumer_ok "consumer.elf on QEMU mps2-an386" "$T/cmake-arm/out"
fi

echo "the root CMakeLists.txt installs make install's layout"
# the limits make install was given (EXTRA_CFLAGS), as VIGIL_LIMITS
limits=""
for f in ${EXTRA_CFLAGS:-}; do case $f in -DVIGIL_*) limits="$limits${limits:+;}${f#-D}" ;; esac; done
if run "cmake (root)" "$T/cmake-core.configure.log" $CMAKE -S . -B "$T/cmake-core" -DVIGIL_LIMITS="$limits" &&
    run "cmake --build (root)" "$T/cmake-core.build.log" $CMAKE --build "$T/cmake-core" -j 2 &&
    run "cmake --install (root)" "$T/cmake-core.install.log" \
      $CMAKE --install "$T/cmake-core" --prefix "$T/cmake-root"; then
  (cd "$T/cmake-root" && find . -type f | sed 's|^\./||' | sort) > "$T/cmake-found"
  extra=$(grep -v -x -F -f "$T/listed" "$T/cmake-found" | grep -v '^lib/cmake/vigil/vigil-targets-[a-z]*\.cmake$' || true)
  [ -z "$extra" ] && ok "$(wc -l < "$T/cmake-found") files, every one where make install puts it" ||
    bad "cmake --install wrote files make install does not: $extra"
  n=0 diff=""
  for h in include/vigil/*.h; do n=$((n + 1)); cmp -s "$h" "$T/cmake-root/$h" || diff="$diff $h"; done
  cmp -s "$ROOT/include/vigil/limits_installed.h" "$T/cmake-root/include/vigil/limits_installed.h" ||
    diff="$diff limits_installed.h"
  [ -z "$diff" ] && ok "headers and pinned limits identical to make install's" || bad "differ:$diff"
  # the CMake install's own vigil.pc, used where it was installed
  # shellcheck disable=SC2086
  if run "cc against the CMake install's vigil.pc" "$T/cmake-root.build.log" \
      $CC -std=c99 -Wall -Wextra -Werror tests/install/consumer.c \
      $(PKG_CONFIG_LIBDIR="$T/cmake-root/lib/pkgconfig" $PKG_CONFIG --cflags --libs vigil) \
      -o "$T/cmake-root-consumer"; then
    "$T/cmake-root-consumer" > "$T/cmake-root.out" 2>&1
    consumer_ok "$CC with the CMake install's vigil.pc (cmake --install --prefix)" "$T/cmake-root.out"
  fi
fi

echo "make uninstall"
if run "make uninstall" "$T/uninstall.log" $MAKE --no-print-directory uninstall DESTDIR="$DESTDIR" PREFIX="$PREFIX"; then
  if [ -e "$DESTDIR" ]; then
    bad "left behind: $(find "$DESTDIR" | sed "s|^$DESTDIR||" | tr '\n' ' ')"
  else ok "$(tail -n 1 "$T/uninstall.log" | sed "s|$TREE/||"); nothing left (not even $BUILD/test-install/root)"; fi
fi
finish
echo "test-install: passed"
