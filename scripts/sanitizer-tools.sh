# Sourced by check-hostile.sh and check-tsan.sh (needs their die()): checks that the clang
# toolchain is there and sets GENERATOR (Ninja when installed) and LAUNCHER (ccache when
# installed) for their cmake calls. Usage: require_sanitizer_tools clang clang++ cmake [ctest]
require_sanitizer_tools() {
  local tool
  for tool in "$@"; do
    command -v "$tool" >/dev/null || die "$tool not found on PATH (apt-get install clang cmake)"
  done
  GENERATOR=()
  if command -v ninja >/dev/null; then GENERATOR=(-G Ninja); fi
  LAUNCHER=()
  if command -v ccache >/dev/null; then
    LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
}
