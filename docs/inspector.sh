#!/usr/bin/env bash
# docs/inspector.sh: the inspector's pages of the two runs of Appendix A, in docs/.
# Run from the repository, in its virtual environment; the pages are made from the runs of
# the code as it is (uxo demo ... --inspect), so they change when the agent does.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for d in gather blowup; do
  uxo demo "$d" --fast --inspect --events "$tmp/appendix-a-$d.jsonl" > /dev/null
  uxo report "$tmp/appendix-a-$d.jsonl" -o "docs/appendix-a-$d.html" \
    --title "Appendix A: uxo demo $d"
done
