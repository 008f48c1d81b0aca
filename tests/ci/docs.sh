#!/usr/bin/env bash
# The documentation site (issue 24): install the docs extra, build the HTML with warnings as
# errors (broken cross-references included: nitpicky), run the pages' examples with the doctest
# builder, then check the built site in headless Chromium (tests/ci/docs_browser.py).
#
#   bash tests/ci/docs.sh            # the site is then in docs/_build/html/index.html
#
# PYTHON (default: python) is the interpreter; DOCS_INSTALL=0 skips `pip install -e '.[docs]'`;
# DOCS_BROWSER=0 skips the browser test. Chromium and its driver are installed with apt-get
# when missing (CI runs as root).
set -euo pipefail
cd "$(dirname "$0")/../.."
PY=${PYTHON:-python}
OUT=docs/_build

if [ "${DOCS_INSTALL:-1}" != 0 ]; then
  "$PY" -m pip install -q -e '.[docs]'
fi

start=$(date +%s.%N)
"$PY" -m sphinx -W --keep-going -q -b html -d "$OUT/doctrees" docs "$OUT/html"
built=$(date +%s.%N)
"$PY" -m sphinx -W --keep-going -q -b doctest -d "$OUT/doctrees" docs "$OUT/doctest"
tested=$(date +%s.%N)
pages=$(cd "$OUT/html" && find . -name '*.html' -not -path './_*' | wc -l)
sources=$(find docs -path docs/_build -prune -o \( -name '*.md' -o -name '*.rst' \) -print \
          | grep -v -e '^docs/_' -e '/README.md$' -e '^docs/automata/' | wc -l)
"$PY" -c "print(f'docs: html build {$built - $start:.1f} s, doctest {$tested - $built:.1f} s; \
$pages HTML pages ($sources source pages)')"
echo "docs: doctest builder: $(sed -n '/^Doctest summary/,$p' "$OUT/doctest/output.txt" \
  | grep -E '^ +[0-9]+ (tests?|failures? in tests)' | xargs)"

if [ "${DOCS_BROWSER:-1}" != 0 ]; then
  if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium chromium-driver >/dev/null
  fi
  "$PY" tests/ci/docs_browser.py "$OUT/html"
fi
