#!/usr/bin/env bash
# Short atheris fuzz runs of the guard parser, the YAML net loader (issue 6, item 3) and the
# stream line reader (issue 14, item 2).
# Not part of `make test`. Usage: tests/fuzz/run.sh [SECONDS_PER_TARGET]   (default 60)
#   make fuzz                     installs atheris (the 'fuzz' extra) and runs this
# A crash leaves crash-<hash> in the current folder: replay it with
#   .venv/bin/python tests/fuzz/fuzz_guards.py crash-<hash>
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
py="${PYTHON:-$root/.venv/bin/python}"
seconds="${1:-60}"
"$py" -c "import atheris" 2>/dev/null || {
  echo "atheris is not installed: $py -m pip install atheris (or: make fuzz)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for target in guards loader stream; do
  echo "== fuzz_$target for ${seconds}s"
  mkdir -p "$work/$target"
  cp "$here/corpus/$target/"* "$work/$target/" 2>/dev/null || true
  "$py" "$here/fuzz_$target.py" "$work/$target" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -print_final_stats=1
done
echo "no crash found"
