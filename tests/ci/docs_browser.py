"""The built documentation site in a real browser (run by tests/ci/docs.sh, not by pytest).

``python tests/ci/docs_browser.py docs/_build/html`` serves the site on a free local port
(``http.server``, loopback only) and opens it in headless Chromium through selenium. On the
index, one tutorial page (the first under ``tutorials/``, else the index's first toctree link),
the CLI reference, the API reference and every page that has figures (an ``<img>`` in its
HTML: the tutorials, how-tos and explanations that show ``docs/figures/*.png``), it checks:

* the page renders: HTTP 200, a ``<title>`` naming dosbench, an ``<h1>``, no "404";
* every internal link resolves: its page answers 200 and its ``#fragment`` is an ``id`` there;
* every ``<img>`` loaded: each is made eager and scrolled into view, and must then be
  ``complete`` with ``naturalWidth > 0`` (a missing or corrupt PNG has ``naturalWidth`` 0);
* some page has figures at all (the site shows figures since issue 24; none is a problem).
* the math of every page under ``explanation/`` (and of ``MATH_PAGE``) is typeset by MathJax
  with no error: no ``mjx-merror`` (reported with its message and formula), no undefined
  macro, no raw ``\\(`` / ``$$`` delimiter left in the text.

Exit status 1 with one line per problem; 0 with a summary otherwise.
"""

from __future__ import annotations

import functools
import http.server
import re
import shutil
import sys
import threading
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

from selenium import webdriver
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import WebDriverWait

__all__ = ["main", "pages_to_check", "figure_pages", "check_page", "check_math", "math_pages"]


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    handler = functools.partial(_Quiet, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def browser() -> webdriver.Chrome:
    options = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                "--window-size=1280,1024"):
        options.add_argument(arg)
    binary = shutil.which("chromium") or shutil.which("chromium-browser")
    if binary:
        options.binary_location = binary
    driver = shutil.which("chromedriver")
    return webdriver.Chrome(options=options, service=Service(driver) if driver else None)


def fetch(url: str, cache: dict[str, tuple[int, str]]) -> tuple[int, str]:
    if url not in cache:
        try:
            with urllib.request.urlopen(url, timeout=30) as response:
                body = response.read()
                text = body.decode("utf-8", "replace") if url.endswith((".html", "/")) else ""
                cache[url] = (response.status, text)
        except urllib.error.HTTPError as error:
            cache[url] = (error.code, "")
        except Exception as error:  # connection refused, ...
            cache[url] = (0, str(error))
    return cache[url]


def figure_pages(root: Path) -> list[str]:
    """The pages with an ``<img>`` in their HTML, relative to the site root, sorted."""
    found = []
    for path in sorted(root.rglob("*.html")):
        rel = path.relative_to(root).as_posix()
        if rel.startswith("_") or rel in ("genindex.html", "py-modindex.html", "search.html"):
            continue
        if re.search(r"<img\b", path.read_text(encoding="utf-8", errors="replace")):
            found.append(rel)
    return found


def pages_to_check(root: Path) -> dict[str, str]:
    """role -> path relative to the site root (every page with figures is a role of its own)."""
    pages = {"index": "index.html"}
    tutorials = sorted(p for p in (root / "tutorials").glob("*.html")) \
        if (root / "tutorials").is_dir() else []
    if tutorials:
        pages["tutorial"] = tutorials[0].relative_to(root).as_posix()
    else:
        index = (root / "index.html").read_text(encoding="utf-8")
        first = re.search(r'<li class="toctree-l1"><a class="reference internal" href="([^"#]+)',
                          index)
        if first:
            pages["tutorial (first toctree link)"] = first.group(1)
    pages["CLI reference"] = "reference/cli.html"
    pages["API reference"] = "reference/api.html"
    for number, rel in enumerate((r for r in figure_pages(root) if r not in pages.values()), 1):
        pages[f"page with figures {number}"] = rel
    return pages


def check_page(driver, base: str, role: str, rel: str, cache: dict) -> tuple[list[str], int, int]:
    problems = []
    url = urllib.parse.urljoin(base, rel)
    status, _ = fetch(url, cache)
    if status != 200:
        return [f"{role} {rel}: HTTP {status}"], 0, 0
    driver.get(url)
    WebDriverWait(driver, 30).until(
        lambda d: d.execute_script("return document.readyState") == "complete")
    title = driver.title
    if "dosbench" not in title:
        problems.append(f"{role} {rel}: title {title!r} does not name dosbench")
    if not driver.find_elements("css selector", "article h1, h1"):
        problems.append(f"{role} {rel}: no <h1>")
    heading = " ".join(e.text for e in driver.find_elements("css selector", "h1"))
    if "404" in title or "404" in heading or "Not Found" in heading:
        problems.append(f"{role} {rel}: looks like a 404 page ({title!r})")
    links = driver.execute_script(
        "return Array.from(document.querySelectorAll('a[href]')).map(a => a.href)")
    internal = sorted({h for h in links if h.startswith(base)})
    for href in internal:
        page, _, fragment = href.partition("#")
        status, text = fetch(page, cache)
        if status != 200:
            problems.append(f"{role} {rel}: link {href} -> HTTP {status}")
        elif fragment and text and not re.search(
                r'\bid="' + re.escape(urllib.parse.unquote(fragment)) + '"', text):
            problems.append(f"{role} {rel}: link {href}: no id {fragment!r} on that page")
    # lazy images load only near the viewport: make every image eager and visit it, then wait
    driver.execute_script(
        "for (const i of document.images) { i.loading = 'eager'; i.scrollIntoView(); }")
    try:
        WebDriverWait(driver, 30).until(lambda d: d.execute_script(
            "return Array.from(document.images).every(i => i.complete)"))
    except TimeoutException:
        pass                            # reported below, image by image
    images = driver.execute_script(
        "return Array.from(document.images).map(i => [i.currentSrc || i.src, i.complete,"
        " i.naturalWidth])")
    for src, complete, width in images:
        if not complete or not width:
            problems.append(f"{role} {rel}: image {src} did not load (naturalWidth {width})")
    return problems, len(internal), len(images)


#: A page with display and inline math: MathJax (shipped with the site) must typeset it.
MATH_PAGE = "explanation/decision.html"

#: The pages whose proofs are written in math: every page under this folder is typeset and
#: checked for MathJax errors: a TeX error (an ``mjx-merror`` in the page, an ``merror`` in the
#: MathML of a formula) or an unknown macro (which MathJax's ``noundefined`` shows as red text),
#: each reported with the formula's TeX.
MATH_FOLDER = "explanation"

_MATH_ERRORS = r"""
const done = arguments[arguments.length - 1];
const report = () => {
  const bad = [];
  try {
    for (const item of MathJax.startup.document.math) {
      const mml = MathJax.startup.toMML(item.root);
      const error = mml.match(/<merror[^>]*data-mjx-error="([^"]*)"/);
      if (error || mml.includes('<merror')) {
        bad.push((error ? error[1] : 'error') + ' in: ' + item.math);
      } else if (/<mtext mathcolor="red">\\[A-Za-z]+/.test(mml)) {
        bad.push('undefined macro in: ' + item.math);
      }
    }
  } catch (e) {
    bad.push('the typeset math could not be inspected: ' + e);
  }
  const merrors = document.querySelectorAll('mjx-merror');
  if (merrors.length > 0 && bad.length === 0) {
    for (const e of merrors) bad.push(e.getAttribute('data-mjx-error') || e.textContent);
  }
  done([document.querySelectorAll('mjx-container').length, bad]);
};
if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
  MathJax.startup.promise.then(report, report);
} else {
  report();
}
"""


def math_pages(root: Path) -> list[str]:
    """Every built page under :data:`MATH_FOLDER` (relative to ``root``), sorted."""
    return sorted(p.relative_to(root).as_posix() for p in (root / MATH_FOLDER).glob("*.html"))


def check_math(driver, base: str, rel: str) -> tuple[list[str], int]:
    """The math of ``rel`` is typeset without error: MathJax made ``mjx-container`` elements,
    none holds an error (``mjx-merror``, reported with its message and TeX) or an undefined
    macro, and no raw ``\\(`` / ``$$`` delimiter is left in the visible text."""
    driver.get(urllib.parse.urljoin(base, rel))
    try:
        WebDriverWait(driver, 30).until(lambda d: d.execute_script(
            "return document.querySelectorAll('mjx-container').length > 0"))
    except TimeoutException:
        return [f"math {rel}: MathJax typeset nothing (no mjx-container after 30 s)"], 0
    driver.set_script_timeout(60)
    count, errors = driver.execute_async_script(_MATH_ERRORS)
    problems = [f"math {rel}: MathJax error: {e}" for e in errors]
    text = driver.execute_script("return document.querySelector('article').innerText")
    raw = [d for d in ("\\(", "\\[", "$$") if d in text]
    if raw:
        problems.append(f"math {rel}: raw delimiters {raw} in the text")
    return problems, count


def main(argv: list[str]) -> int:
    root = Path(argv[1] if len(argv) > 1 else "docs/_build/html").resolve()
    if not (root / "index.html").exists():
        print(f"docs_browser: no built site at {root} (run tests/ci/docs.sh)", file=sys.stderr)
        return 1
    server, base = serve(root)
    driver = browser()
    problems, cache, summary = [], {}, []
    try:
        pages = pages_to_check(root)
        with_figures = figure_pages(root)
        if not with_figures:
            problems.append("no page has figures (an <img>): docs/figures/*.png are not shown")
        images_checked = 0
        for role, rel in pages.items():
            found, links, images = check_page(driver, base, role, rel, cache)
            problems += found
            images_checked += images
            if not role.startswith("page with figures"):
                summary.append(f"{role} ({rel}): {links} internal links, {images} images")
        summary.append(f"{len(with_figures)} pages with figures ({', '.join(with_figures)}), "
                       f"{images_checked} images checked")
        typeset = {}
        for rel in dict.fromkeys([MATH_PAGE, *math_pages(root)]):
            found, typeset[rel] = check_math(driver, base, rel)
            problems += found
        summary.append(f"math ({len(typeset)} pages, {MATH_FOLDER}/ and {MATH_PAGE}): "
                       f"{sum(typeset.values())} formulas typeset")
    finally:
        driver.quit()
        server.shutdown()
    for problem in problems:
        print("docs_browser:", problem, file=sys.stderr)
    print("docs_browser: " + "; ".join(summary))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
