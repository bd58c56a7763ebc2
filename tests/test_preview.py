"""`imcgen preview` end to end in a real headless browser (Debian's chromium,
driven by Playwright): open the page, edit the spec on disk and see the new field
appear, break the spec and see the diagnostic, fix it and see the docs again."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture()
def preview(tmp_path: Path):  # type: ignore[no-untyped-def]
    spec = tmp_path / "IMC.xml"
    spec.write_bytes(PROJECT_SPEC.read_bytes())
    proc = subprocess.Popen(
        [sys.executable, "-m", "imcgen", "preview", "--spec", str(spec), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    assert m, (
        f"preview did not say where it serves: {line!r} {proc.stderr.read() if proc.poll() is not None else ''}"
    )
    try:
        yield spec, f"http://127.0.0.1:{m.group(1)}/"
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_preview_follows_edits_in_a_browser(preview, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from playwright.sync_api import expect, sync_playwright

    spec, url = preview
    original = spec.read_text()
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page()
        page.goto(url)
        expect(page.locator("body")).to_contain_text("TrexPlan")
        # the Autonomy page: every message of spec/IMC.xml is there
        page.get_by_role("link", name=re.compile("Autonomy")).first.click()
        expect(page.locator("body")).to_contain_text("reactor")
        autonomy = page.url
        page.screenshot(path=str(tmp_path / "before.png"))

        # a new field appears without a manual reload
        edited = original.replace(
            '<field name="Reactor name" abbrev="reactor" type="plaintext"/>',
            '<field name="Reactor name" abbrev="reactor" type="plaintext"/>\n'
            '    <field name="Plan Horizon" abbrev="horizon_imcgen_test" type="fp32_t" unit="s"/>',
        )
        assert edited != original
        spec.write_text(edited)
        expect(page.locator("body")).to_contain_text("horizon_imcgen_test", timeout=15000)

        # a broken spec shows its diagnostic with file:line instead of stale docs
        spec.write_text(edited.replace("</messages>", ""))
        expect(page.locator("#imcgen-errors")).to_be_visible(timeout=15000)
        expect(page.locator("body")).to_contain_text(f"{spec}:")
        expect(page.locator("body")).to_contain_text("error: malformed XML")
        expect(page.locator("body")).not_to_contain_text("horizon_imcgen_test")
        page.screenshot(path=str(tmp_path / "broken.png"))

        # fixed: the docs are back
        spec.write_text(edited)
        expect(page.locator("body")).to_contain_text("horizon_imcgen_test", timeout=15000)
        assert page.locator("#imcgen-errors").count() == 0
        assert page.url == autonomy
        browser.close()


def test_preview_listens_on_loopback_only(preview) -> None:  # type: ignore[no-untyped-def]
    import socket
    import urllib.request

    _, url = preview
    with urllib.request.urlopen(url + "__imcgen/version", timeout=5) as r:
        assert isinstance(__import__("json").loads(r.read())["version"], int)
    port = int(url.rsplit(":", 1)[1].strip("/"))
    # not reachable on another local address of this machine
    others = {ai[4][0] for ai in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET)} - {
        "127.0.0.1"
    }
    for addr in others:
        with socket.socket() as s:
            s.settimeout(1)
            assert s.connect_ex((addr, port)) != 0, f"preview answers on {addr}"


def test_preview_rejects_bad_port() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "imcgen", "preview", "--spec", str(PROJECT_SPEC), "--port", "70000"],
        check=False,
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert r.returncode == 1 and "not in 0..65535" in r.stderr


def test_preview_compare_serves_the_changes_page(tmp_path: Path) -> None:
    import urllib.request

    old = tmp_path / "old.xml"
    new = tmp_path / "new.xml"
    text = PROJECT_SPEC.read_text()
    old.write_text(text)
    new.write_text(
        text.replace('abbrev="goal_xml" type="plaintext"', 'abbrev="goal_xml" type="rawdata"')
    )
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "imcgen",
            "preview",
            "--spec",
            str(new),
            "--compare",
            str(old),
            "--port",
            "0",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
        assert m
        base = f"http://127.0.0.1:{m.group(1)}/"
        with urllib.request.urlopen(base + "changes.html", timeout=10) as r:
            page = r.read().decode()
        assert "field_type_changed" in page and "goal_xml" in page
        with urllib.request.urlopen(base + "autonomy.html", timeout=10) as r:
            assert "wire-breaking" in r.read().decode()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
