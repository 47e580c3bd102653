# Sourced by the cross-platform checks (tests/win64, tests/aarch64).
skip() { echo "SKIP: $*"; exit 77; }  # exit 77: the pytest wrappers skip with this line
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.2f", b - a }'; }
absolute() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
