"""Helpers of the report's browser test (imported, not collected): the system Chromium
driven by Playwright, and what a page must satisfy."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

#: Debian's chromium first; CHROMIUM overrides.
CANDIDATES = ("/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome")


def chromium_path() -> str | None:
    env = os.environ.get("CHROMIUM")
    if env:
        return env
    for c in CANDIDATES:
        if Path(c).exists():
            return c
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    return found


CHECK_JS = """() => {
  const out = {missing: [], broken: [], images: 0, links: 0};
  for (const a of document.querySelectorAll('a[href^="#"]')) {
    out.links++;
    const id = decodeURIComponent(a.getAttribute('href').slice(1));
    if (!document.getElementById(id)) out.missing.push(id);
  }
  for (const img of document.images) {
    out.images++;
    if (!img.complete || img.naturalWidth === 0) out.broken.push(img.alt);
  }
  out.scrollWidth = document.documentElement.scrollWidth;
  out.clientWidth = document.documentElement.clientWidth;
  return out;
}"""

OPEN_ALL_JS = "() => { for (const d of document.querySelectorAll('details')) d.open = true; }"


def inspect(html: Path, widths=(1400, 420), screenshots: Path | None = None) -> dict:
    """Load ``html`` at each width: console errors, links, images, overflow (all
    ``<details>`` opened, so folded tables count too)."""
    from playwright.sync_api import sync_playwright

    results = {}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium_path(), headless=True,
                                    args=["--no-sandbox", "--disable-gpu"])
        try:
            for w in widths:
                page = browser.new_page(viewport={"width": w, "height": 900})
                errors = []
                page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
                page.on("pageerror", lambda e: errors.append(str(e)))
                page.goto(html.resolve().as_uri(), wait_until="load")
                page.wait_for_function("() => Array.from(document.images).every(i => i.complete)")
                if screenshots is not None:
                    page.screenshot(path=str(screenshots / f"report_{w}.png"), full_page=False)
                page.evaluate(OPEN_ALL_JS)
                r = page.evaluate(CHECK_JS)
                r["errors"] = errors
                results[w] = r
                page.close()
        finally:
            browser.close()
    return results
