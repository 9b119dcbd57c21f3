#!/usr/bin/env bash
# Checks that every library file named by absolute path in the CMake configs our build finds
# (OMPL's, Assimp's, FCL's) exists. Debian's omplConfig.cmake links libboost_filesystem.so and
# libboost_system.so by path without depending on their -dev packages, so a machine without
# them configures fine and fails only at link time with "No rule to make target ...".
# Run by install-deps.sh after installing; exits non-zero naming the path and its package.
set -euo pipefail
configs=(
  /usr/share/ompl/cmake/omplConfig.cmake
  /usr/lib/x86_64-linux-gnu/cmake/assimp-5.2/assimpTargets.cmake
  /usr/lib/x86_64-linux-gnu/cmake/fcl/fcl-targets.cmake
)
# The package that ships a path, for the files a fresh machine is known to lack.
package_for() {
  case "$(basename "$1")" in
    libboost_*.so) local n; n=$(basename "$1" .so); echo "libboost-${n#libboost_}-dev" | tr _ - ;;
    libz.so) echo zlib1g-dev ;;
    *) echo "the -dev package that ships it (apt-file search $1)" ;;
  esac
}
missing=0
for config in "${configs[@]}"; do
  [ -f "$config" ] || { echo "check-found-configs: $config: not found (is its -dev package installed?)" >&2; missing=1; continue; }
  while read -r lib; do
    [ -e "$lib" ] && continue
    echo "check-found-configs: $config names $lib, which does not exist; install $(package_for "$lib")" >&2
    missing=1
  done < <(grep -o '/usr/lib[^;" )>]*\.\(so\|a\)\b' "$config" | sort -u)
done
[ "$missing" -eq 0 ] && echo "check-found-configs: every library the found CMake configs name exists"
exit "$missing"
