#!/usr/bin/env python3
"""Opens every HTML page under the given folders in headless Chromium and checks what a reader
would see: every image loads (naturalWidth > 0), no console error or uncaught exception, no
failed request, every local link and #anchor leads somewhere. Saves a full-page screenshot of
each page for a person to look at.

Usage: browser_check.py [--shots DIR] [--width PX] FOLDER_OR_HTML...
Exit 0 when every page passes, 1 when one fails (one line per problem), 2 on bad usage.
Talks to Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe): python3's
standard library only.
"""

import argparse
import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse
from pathlib import Path

LOAD_TIMEOUT_S = 30.0  # a report with a dozen plots loads in well under a second
MAX_SHOT_HEIGHT_PX = 12000  # full page, but not an endless one

# Runs in the page after load: images, links and anchors, as JSON.
PROBE = r"""
(() => {
  const images = [...document.images].map(i => ({
    src: i.currentSrc || i.src, ok: i.complete && i.naturalWidth > 0, w: i.naturalWidth}));
  const links = [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href'));
  const ids = [...document.querySelectorAll('[id]')].map(e => e.id)
      .concat([...document.querySelectorAll('a[name]')].map(e => e.name));
  const media = [...document.querySelectorAll('video[src], source[src], video source')]
      .map(v => v.getAttribute('src')).filter(s => s);
  return JSON.stringify({images, links, ids, media, title: document.title,
                         height: document.documentElement.scrollHeight,
                         text: document.body ? document.body.innerText.length : 0});
})()
"""


class Chromium:
    """A headless Chromium driven over the DevTools pipe (fd 3 in, fd 4 out, NUL-separated)."""

    def __init__(self, binary, profile):
        # Chromium's ends above fd 10 first, so that placing them at 3 and 4 clobbers nothing
        r, self._to_chrome = os.pipe()
        self._from_chrome, w = os.pipe()
        to_chrome_r, from_chrome_w = fcntl.fcntl(r, fcntl.F_DUPFD, 10), fcntl.fcntl(w, fcntl.F_DUPFD, 10)
        os.close(r)
        os.close(w)
        args = [binary, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                "--no-default-browser-check", "--disable-extensions", "--hide-scrollbars",
                "--remote-debugging-pipe", f"--user-data-dir={profile}", "about:blank"]

        # dup2 onto another number makes 3 and 4 inheritable; the originals close on exec
        def child_fds():
            os.dup2(to_chrome_r, 3)
            os.dup2(from_chrome_w, 4)

        self._proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, preexec_fn=child_fds,
                                      close_fds=False)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            if time.monotonic() > deadline:
                raise TimeoutError("no answer from Chromium")
            chunk = os.read(self._from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the DevTools pipe")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def send(self, method, params=None, session=None, timeout=LOAD_TIMEOUT_S):
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_chrome, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self._next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error'].get('message')}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, session, timeout=LOAD_TIMEOUT_S):
        deadline = time.monotonic() + timeout
        for i, m in enumerate(self.events):
            if m.get("method") == method and m.get("sessionId") == session:
                del self.events[i]
                return m
        while True:
            m = self._read_message(deadline)
            if m.get("method") == method and m.get("sessionId") == session:
                return m
            self.events.append(m)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self._proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()


def local_target(page, href):
    """The file a relative or file: link names, or None for web links and mail."""
    parsed = urllib.parse.urlparse(href)
    if parsed.scheme in ("http", "https", "mailto", "data", "javascript"):
        return None
    if parsed.scheme == "file":
        return Path(urllib.parse.unquote(parsed.path))
    if not parsed.path:
        return None
    return (page.parent / urllib.parse.unquote(parsed.path)).resolve()


def check_page(browser, page, shots, root, width):
    problems = []
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})[
        "sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        browser.send(f"{domain}.enable", session=session)
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False},
                 session=session)
    browser.events.clear()
    browser.send("Page.navigate", {"url": page.as_uri()}, session=session)
    browser.wait_event("Page.loadEventFired", session)
    probe = json.loads(browser.send("Runtime.evaluate", {"expression": PROBE,
                                                         "returnByValue": True},
                                    session=session)["result"]["value"])

    # what the page logged while loading
    urls = {m["params"]["requestId"]: m["params"]["request"]["url"] for m in browser.events
            if m.get("method") == "Network.requestWillBeSent"}
    for m in browser.events:
        if m.get("sessionId") != session:
            continue
        p = m.get("params", {})
        if m["method"] == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            text = d.get("exception", {}).get("description") or d.get("text")
            problems.append(f"uncaught exception: {str(text).splitlines()[0]}")
        elif m["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            args = " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"])
            problems.append(f"console.{p['type']}: {args}")
        elif m["method"] == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            problems.append(f"console error ({e.get('source')}): {e.get('text')} {e.get('url', '')}")
        elif m["method"] == "Network.loadingFailed":
            url = urls.get(p.get("requestId"), "?")
            problems.append(f"request failed: {p.get('errorText')} {url}")
    browser.events.clear()

    if not probe["title"]:
        problems.append("no <title>")
    if probe["text"] == 0:
        problems.append("no text in <body>")
    for img in probe["images"]:
        if not img["ok"]:
            problems.append(f"image does not load: {img['src']}")
    ids = set(probe["ids"])
    for href in probe["links"] + probe["media"]:
        if href.startswith("#"):
            if href[1:] and urllib.parse.unquote(href[1:]) not in ids:
                problems.append(f"link to a missing anchor: {href}")
            continue
        path = local_target(page, href)
        if path is not None and not path.exists():
            problems.append(f"broken link: {href}")

    rel = page.relative_to(root) if root in page.parents else Path(page.name)
    shot = shots / (str(rel.with_suffix("")).replace(os.sep, "__") + ".png")
    height = max(300, min(int(probe["height"]), MAX_SHOT_HEIGHT_PX))
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
                 session=session)
    data = browser.send("Page.captureScreenshot", {"format": "png"}, session=session)["data"]
    shot.write_bytes(base64.b64decode(data))
    browser.send("Target.closeTarget", {"targetId": target})
    return problems, probe, shot


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", help="HTML files, or folders searched for *.html")
    ap.add_argument("--shots", default="browser-shots", help="folder for the screenshots")
    ap.add_argument("--width", type=int, default=1280, help="viewport width (px)")
    ap.add_argument("--chromium", default=os.environ.get("CHROMIUM", "chromium"))
    a = ap.parse_args()

    binary = shutil.which(a.chromium)
    if not binary:
        print(f"browser_check: '{a.chromium}' is not on PATH (apt-get install chromium)",
              file=sys.stderr)
        return 2
    pages = []
    for p in map(Path, a.paths):
        if p.is_dir():
            pages += sorted(q.resolve() for q in p.rglob("*.html"))
        elif p.is_file() and p.suffix == ".html":
            pages.append(p.resolve())
        else:
            print(f"browser_check: {p}: not an HTML file or a folder", file=sys.stderr)
            return 2
    if not pages:
        print(f"browser_check: no HTML page under {' '.join(a.paths)}", file=sys.stderr)
        return 2
    root = Path(os.path.commonpath([str(p.parent) for p in pages]))
    shots = Path(a.shots)
    shots.mkdir(parents=True, exist_ok=True)

    failed = 0
    with tempfile.TemporaryDirectory(prefix="hapsim-chromium-") as profile:
        browser = Chromium(binary, profile)
        try:
            for page in pages:
                try:
                    problems, probe, shot = check_page(browser, page, shots, root, a.width)
                except (RuntimeError, TimeoutError) as e:
                    problems, probe, shot = [str(e)], {"images": [], "links": []}, None
                if problems:
                    failed += 1
                    for p in problems:
                        print(f"FAIL {page}: {p}")
                else:
                    print(f"ok   {page}: {len(probe['images'])} images, {len(probe['links'])} "
                          f"links; screenshot {shot}")
        finally:
            browser.close()
    print(f"browser_check: {len(pages) - failed} of {len(pages)} pages passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
