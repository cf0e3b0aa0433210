# Sourced by scripts/test and scripts/sanitize. ctest ANDs repeated -LE options (a test is
# left out only when every one matches), so a tree's own exclusion and the user's are merged
# into one regex: exclude_label LABEL ARGS... sets CTEST_ARGS to ARGS with LABEL excluded too.
exclude_label() {
  local label=$1 merged=0
  shift
  CTEST_ARGS=()
  while [ $# -gt 0 ]; do
    case $1 in
      -LE|--label-exclude)
        [ $# -ge 2 ] || { echo "ctest: $1 needs a regex" >&2; return 2; }
        CTEST_ARGS+=("$1" "$label|$2"); merged=1; shift 2 ;;
      *) CTEST_ARGS+=("$1"); shift ;;
    esac
  done
  [ $merged = 1 ] || CTEST_ARGS+=(-LE "$label")
}
