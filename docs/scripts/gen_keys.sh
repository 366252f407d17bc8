#!/usr/bin/env bash
# Regenerates docs/keys/<format>.md from `wedgeshift keys <format>` for every format that
# `wedgeshift keys --list` names (and removes tables of formats that no longer exist).
# .ci/docs checks that the committed tables equal this output.
#
#   bash docs/scripts/gen_keys.sh [path/to/wedgeshift]     # default build/app/wedgeshift
set -euo pipefail
TOOL=${1:+$(realpath -m "$1")}   # as given, from the caller's folder
cd "$(dirname "$0")/../.."
TOOL=${TOOL:-build/app/wedgeshift}
[[ -x $TOOL ]] || { echo "gen_keys: $TOOL: no such executable (build the wedgeshift target)" >&2; exit 1; }
mkdir -p docs/keys
mapfile -t FORMATS < <("$TOOL" keys --list)
declare -A KNOWN=()
for fmt in "${FORMATS[@]}"; do KNOWN[$fmt]=1; done
for f in docs/keys/*.md; do
  [[ -e $f ]] || continue
  name=$(basename "$f" .md)
  [[ -n ${KNOWN[$name]:-} ]] || { echo "gen_keys: removing $f"; rm "$f"; }
done
for fmt in "${FORMATS[@]}"; do
  "$TOOL" keys "$fmt" > "docs/keys/$fmt.md.tmp"
  mv "docs/keys/$fmt.md.tmp" "docs/keys/$fmt.md"
done
echo "gen_keys: ${#FORMATS[@]} tables in docs/keys/"
