# budget: 120
# rprime as a library: install the release build into a
# temporary prefix, then build and run examples/my_robot against it twice,
# through find_package(rprime) and through pkg-config (rprime.pc), and
# check that the installed tree is relocatable. Reuses build/release from
# stage 50 when it is there; builds only what the install needs.
set -euo pipefail
tools/install-deps build
pkg-config --version >/dev/null 2>&1 || { echo "60-install: pkg-config missing" >&2; exit 1; }

build=${RPRIME_INSTALL_BUILD:-build/release}  # override to test another tree
[ -f "$build/CMakeCache.txt" ] || cmake --preset release >/dev/null
cmake --build "$build" -j2 --target rprime_installables

work=$(mktemp -d /tmp/rprime-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
echo "::: installed $(grep -c '^-- Installing' "$work/install.log") files into $prefix"

pc=$(find "$prefix" -name rprime.pc -path '*/pkgconfig/*' | head -n1)
cfg=$(find "$prefix" -name rprimeConfig.cmake | head -n1)
[ -n "$pc" ] && [ -n "$cfg" ] || { echo "60-install: rprime.pc or rprimeConfig.cmake not installed" >&2; exit 1; }
for f in include/rprime/version.hpp include/rprime/core/controller.hpp include/rprime/hal/sonar.hpp \
         include/rprime/control/loop.hpp bin/rprime bin/rprime-sim; do
  test -e "$prefix/$f" || { echo "60-install: $f not installed" >&2; exit 1; }
done
ls "$(dirname "$pc")/.."/librprime_*.a >/dev/null
version=$(sed -n 's/^project(rprime VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)

# 1. find_package(rprime): warnings are errors in the consumer too.
cmake -S examples/my_robot -B "$work/cmake-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_COMPILE_WARNING_AS_ERROR=ON >/dev/null
cmake --build "$work/cmake-build"
"$work/cmake-build/my_robot" 2000 3000 1000 | tee "$work/cmake-run.txt"
grep -q "^my_robot: rprime $version " "$work/cmake-run.txt"

# 2. pkg-config, plain make.
export PKG_CONFIG_PATH="$(dirname "$pc")"
got=$(pkg-config --modversion rprime)
[ "$got" = "$version" ] || { echo "60-install: rprime.pc says $got, project says $version" >&2; exit 1; }
echo "::: pkg-config rprime: $got; $(pkg-config --cflags --libs rprime)"
make -s -C examples/my_robot BUILD="$work/make-build" \
  CXXFLAGS="-O2 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast -Werror"
"$work/make-build/my_robot" 2000 3000 1000 >"$work/make-run.txt"
cmp "$work/cmake-run.txt" "$work/make-run.txt" || { echo "60-install: the two builds behave differently" >&2; exit 1; }

# 3. Relocated: move the prefix, both consumers still find everything.
mv "$prefix" "$work/moved"
export PKG_CONFIG_PATH="${PKG_CONFIG_PATH/$prefix/$work/moved}"
case "$(pkg-config --cflags rprime)" in *"$work/moved/"*) ;; *) echo "60-install: rprime.pc is not relocatable" >&2; exit 1;; esac
cmake -S examples/my_robot -B "$work/moved-build" -G Ninja -DCMAKE_PREFIX_PATH="$work/moved" >/dev/null
cmake --build "$work/moved-build" >/dev/null
"$work/moved-build/my_robot" 200 200 100 >/dev/null
# 4. The relocated programs read their data (worlds, robots) from the
#    prefix's share/rprime, found from the executable: no build or source
#    tree path is compiled into them.
moved="$work/moved"
if miss=$("$moved/bin/rprime-sim" --world no-such-world 2>&1); then
  echo "60-install: rprime-sim accepted an unknown world" >&2; exit 1
fi
case "$miss" in
  *"searched: $moved/share/rprime/worlds") ;;
  *) echo "60-install: rprime-sim did not search (only) the moved prefix: $miss" >&2; exit 1;;
esac
"$moved/bin/rprime-sim" --world corridor --model p3dx --tcp 127.0.0.1:0 --duration 1 >"$work/sim-run.txt" 2>&1 ||
  { echo "60-install: the installed rprime-sim cannot load a shipped world and robot:" >&2; cat "$work/sim-run.txt" >&2; exit 1; }
for f in "$moved"/bin/*; do
  if grep -a -q -F -e "$PWD/sim/" -e "$PWD/tools/" "$f"; then
    echo "60-install: $f names a source-tree path" >&2; exit 1
  fi
done
echo "::: install, find_package, pkg-config, relocation and the programs' data: ok"
