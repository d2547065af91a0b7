#!/usr/bin/env bash
# Build the API reference of sneps's public modules (HTML, from the docstrings) into DIR
# (default docs/api/). Needs the docs extra: pip install -e '.[docs]'. A warning of pdoc's
# (a broken reference, a docstring it cannot read) fails the build.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/api}
python -W error -m pdoc -o "$out" \
  sneps sneps.errors sneps.terms sneps.kb sneps.inference sneps.snepslog sneps.session \
  sneps.acting sneps.acting.executive sneps.acting.scripted sneps.acting.checks \
  sneps.acting.priority sneps.english sneps.agent sneps.knowledge sneps.records sneps.simbody sneps.simrun
echo "API reference written to $out/index.html"
