#!/usr/bin/env bash
# Installs the build into a temporary prefix, moves the prefix, and builds and runs programs
# against the moved install only: CMake package, pkg-config, the installed program and the
# Python binding. Fails if an installed binary holds a path of the source or build tree.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unset NAVIGATOR_MAGNETIC_PATH GEOGRAPHICLIB_MAGNETIC_PATH NAVIGATOR_LIBRARY

cmake --install "$build" --prefix "$work/first" >/dev/null
cp -a "$work/first" "$work/moved"
rm -rf "$work/first"
p="$work/moved"
echo "installed: $(cd "$p" && find . -type f | wc -l) files"
for f in "$p/bin/navigator" "$p"/lib*/libnavigator.so* "$p"/lib*/pkgconfig/navigator.pc \
         "$p"/lib*/cmake/navigator/*.cmake; do
  [ -L "$f" ] && continue
  if grep -q -a -e "$src" -e "$build" "$f"; then
    echo "FAIL: $f holds a path of the source or build tree"; exit 1
  fi
done
echo "no source or build path in the installed files"

# 1. CMake package (find_package + navigator::navigator), C++ and C
cmake -S "$src/tests/install/consumer" -B "$work/cb" -DCMAKE_PREFIX_PATH="$p" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/cb" -j2 >/dev/null
out=$("$work/cb/consumer_cpp")
echo "$out"
grep -q "magnetic models: $p/share/navigator/magnetic" <<<"$out" || {
  echo "FAIL: the models were not found in the prefix"; exit 1; }
"$work/cb/consumer_c"

# 2. pkg-config, C only
export PKG_CONFIG_PATH=$(dirname "$(ls "$p"/lib*/pkgconfig/navigator.pc)")
libdir=$(pkg-config --variable=libdir navigator)
cc -std=c99 -Wall -Werror "$src/tests/install/consumer/consumer.c" -o "$work/consumer_pc" \
   $(pkg-config --cflags --libs navigator) -Wl,-rpath,"$libdir"
echo "pkg-config: $(pkg-config --modversion navigator), $("$work/consumer_pc")"

# 2b. The README's pkg-config recipe, copied literally (its prefix and file names replaced): the
# program it builds starts with no LD_LIBRARY_PATH
recipe=$(sed -n 's/^# pkg-config: //p' "$src/README.md")
[ -n "$recipe" ] || { echo "FAIL: no pkg-config recipe in the README"; exit 1; }
recipe=${recipe//\/opt\/navigator/$p}
recipe=${recipe/app.c/$src/tests/install/consumer/consumer.c -o $work/consumer_readme}
(unset PKG_CONFIG_PATH; eval "$recipe")
env -u LD_LIBRARY_PATH "$work/consumer_readme" >/dev/null || {
  echo "FAIL: the README's pkg-config recipe builds a program that does not start"; exit 1; }
echo "README recipe: builds and runs"

# 3. The installed program finds its models in the moved prefix
"$p/bin/navigator" run --drive "$src/tests/data/rav4_i280.csv" --out "$work/t.csv" --quiet \
  | grep "declination: .*wmm2025"

# 4. The Python binding finds libnavigator.so in the prefix
PYTHONPATH="$p/share/navigator/python" python3 -c "
import navigator
assert navigator.library_path().startswith('$p'), navigator.library_path()
with navigator.Engine() as e:
    e.set_start(48.1, 11.5, 90.0)
    print('python: libnavigator', navigator.version(), 'from', navigator.library_path())
"
echo "install test passed"
