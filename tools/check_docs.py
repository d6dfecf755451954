"""Open every page of the built documentation in headless Chromium and check what a reader sees.

    python tools/check_docs.py                          # after sphinx-build ... docs/_build/html
    python tools/check_docs.py --screenshots shots/     # also full-page PNGs of two pages

Serves ``docs/_build/html`` over HTTP on localhost, opens each page with Selenium driving Debian's
``chromium`` through ``chromedriver`` (``apt-get install chromium chromium-driver``), and
fails (exit 1) on any page with

- a console error (a script that threw, a resource that failed to load),
- an ``<img>`` that did not load (``naturalWidth`` 0),
- an internal link to a file that is not in the build, or to an ``#anchor`` the target lacks.

It prints one line per problem and then the counts of pages, images and links checked.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import sys
import tempfile
import threading
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

REPOSITORY = Path(__file__).resolve().parent.parent
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--window-size=1280,900",
)
SCREENSHOT_PAGES = ("gallery/index.html", "lessons/05_gouraud_and_the_missed_highlight.html")
# What a page reports once it has loaded: its images and its links, after scrolling to the end
# (an image below the fold may wait for it).
PAGE_STATE = """
window.scrollTo(0, document.body.scrollHeight);
return {
  images: Array.from(document.images).map(i => [i.currentSrc || i.src, i.complete, i.naturalWidth]),
  links: Array.from(document.querySelectorAll('a[href]')).map(a => a.href),
};
"""


class Anchors(HTMLParser):
    """Every ``id`` (and old-style ``<a name>``) in one HTML file."""

    def __init__(self) -> None:
        super().__init__()
        self.found: set[str] = set()

    def handle_starttag(self, tag, attrs) -> None:
        for key, value in attrs:
            if key == "id" or (tag == "a" and key == "name"):
                self.found.add(value or "")


@functools.cache
def anchors(path: Path) -> frozenset[str]:
    parser = Anchors()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    return frozenset(parser.found)


def serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    """An HTTP server for ``root`` on a free localhost port, running in a daemon thread."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(root)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


def browser(profile: str) -> webdriver.Chrome:
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (*FLAGS, f"--user-data-dir={profile}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def link_problem(root: Path, base: str, href: str) -> str | None:
    """Why an internal link does not resolve (None if it does, or if it leaves the site)."""
    if not href.startswith(base):
        return None
    parts = urlsplit(href)
    target = root / unquote(parts.path[len(urlsplit(base).path) :])
    if target.is_dir():
        target = target / "index.html"
    if not target.is_file():
        return f"link to missing {target.relative_to(root)}"
    if parts.fragment and target.suffix == ".html" and unquote(parts.fragment) not in anchors(target):
        return f"link to missing anchor #{parts.fragment} in {target.relative_to(root)}"
    return None


def loaded_state(driver: webdriver.Chrome, timeout: float = 10.0) -> dict:
    """The page's images and links once every image has finished (or ``timeout`` passed)."""
    deadline = time.monotonic() + timeout
    while True:
        state = driver.execute_script(PAGE_STATE)
        if all(complete for _, complete, _ in state["images"]) or time.monotonic() > deadline:
            return state
        time.sleep(0.1)


def screenshot(driver: webdriver.Chrome, path: Path) -> None:
    """A full-page PNG: the window made as tall as the page first."""
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(1280, min(max(height, 900), 16000))
    driver.execute_script("window.scrollTo(0, 0)")
    time.sleep(0.3)
    driver.save_screenshot(str(path))
    driver.set_window_size(1280, 900)


def check(root: Path, screenshots: Path | None, shoot: tuple[str, ...] = SCREENSHOT_PAGES) -> int:
    pages = sorted(path.relative_to(root).as_posix() for path in root.rglob("*.html"))
    pages = [page for page in pages if not page.startswith(("_static/", "_sources/", "_images/"))]
    if not pages:
        print(f"check_docs: no pages in {root}; build the site first", file=sys.stderr)
        return 2
    server, base = serve(root)
    problems, image_count, link_count = [], 0, 0
    with tempfile.TemporaryDirectory(prefix="check-docs-profile-") as profile:
        driver = browser(profile)
        try:
            for page in pages:
                driver.get(base + page)
                state = loaded_state(driver)
                for entry in driver.get_log("browser"):
                    if entry["level"] == "SEVERE":
                        problems.append(f"{page}: console error: {entry['message']}")
                for src, complete, width in state["images"]:
                    if not complete or width == 0:
                        problems.append(f"{page}: image did not load: {src}")
                for href in set(state["links"]):
                    problem = link_problem(root, base, href)
                    if problem:
                        problems.append(f"{page}: {problem}")
                image_count += len(state["images"])
                link_count += sum(1 for href in state["links"] if href.startswith(base))
                if screenshots is not None and page in shoot:
                    screenshots.mkdir(parents=True, exist_ok=True)
                    screenshot(driver, screenshots / (page.replace("/", "_").removesuffix(".html") + ".png"))
        finally:
            driver.quit()
            server.shutdown()
    for problem in problems:
        print(problem)
    verdict = "ok" if not problems else f"{len(problems)} problems"
    print(
        f"check_docs: {len(pages)} pages, {image_count} images, "
        f"{link_count} internal links checked: {verdict}"
    )
    return 1 if problems else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html", default=str(REPOSITORY / "docs" / "_build" / "html"), help="the built site")
    parser.add_argument("--screenshots", metavar="DIR", help="save full-page screenshots of some pages here")
    parser.add_argument(
        "--page",
        action="append",
        help=f"a page to screenshot, relative to --html (repeatable; default {', '.join(SCREENSHOT_PAGES)})",
    )
    args = parser.parse_args()
    shots = Path(args.screenshots) if args.screenshots else None
    return check(Path(args.html).resolve(), shots, tuple(args.page or SCREENSHOT_PAGES))


if __name__ == "__main__":
    sys.exit(main())
