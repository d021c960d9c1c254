#!/usr/bin/env bash
# The key references of docs/FORMATS.md ("Airframe file", "Scenario file") against the loader's
# schema.
#   scripts/readme_keys.sh [--write] [TVC_TUNE] [PAGE]      (PAGE: default docs/FORMATS.md)
# Without --write: exit 1 when the text between <!-- keys:FILE:begin --> and <!-- keys:FILE:end -->
# differs from `tvc-tune keys FILE --format markdown`; with --write: replace that text.
set -euo pipefail
write=0
if [[ "${1:-}" == "--write" ]]; then
  write=1
  shift
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
tool="${1:-$root/build/tuner/tvc-tune}"
readme="${2:-$root/docs/FORMATS.md}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

status=0
cp "$readme" "$tmp/readme"
for file in airframe scenario; do
  "$tool" keys "$file" --format markdown >"$tmp/$file.md"
  begin="<!-- keys:$file:begin -->"
  end="<!-- keys:$file:end -->"
  if [[ "$(grep -cxF "$begin" "$tmp/readme")" != 1 || "$(grep -cxF "$end" "$tmp/readme")" != 1 ]]; then
    echo "$readme: expected one '$begin' and one '$end' line" >&2
    exit 1
  fi
  awk -v b="$begin" -v e="$end" '$0 == b {on = 1; next} $0 == e {on = 0} on' "$tmp/readme" \
    >"$tmp/$file.readme"
  if ! cmp -s "$tmp/$file.md" "$tmp/$file.readme"; then
    if ((write)); then
      awk -v b="$begin" -v e="$end" -v f="$tmp/$file.md" '
        $0 == b {print; while ((getline line < f) > 0) print line; skip = 1; next}
        $0 == e {skip = 0}
        !skip' "$tmp/readme" >"$tmp/readme.new"
      mv "$tmp/readme.new" "$tmp/readme"
    else
      echo "$readme: the $file key reference differs from the schema" \
           "(tuner/src/formats/config_schema.cpp):" >&2
      diff "$tmp/$file.readme" "$tmp/$file.md" | head -20 >&2 || true
      echo "regenerate it with: scripts/readme_keys.sh --write $tool $readme" >&2
      status=1
    fi
  fi
done
if ((write)); then
  cp "$tmp/readme" "$readme"
fi
exit "$status"
