"""`imcgen docs --spec NEW --compare OLD`: the HTML docs of NEW with every changed
message marked, old and new field tables side by side, and a linked changes page."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from conftest import IMC_5_4_30, IMC_5_4_31, ROOT, SHARED
from imcgen.codegen.docs import render_compare, render_docs
from imcgen.spec import load
from lxml import html  # type: ignore[import-untyped]

HISTORY = SHARED / "imc" / "history"
DIFF = ROOT / "spec" / "tests" / "diff"


def pages(files: dict[str, str]) -> dict[str, html.HtmlElement]:
    return {name: html.fromstring(text.encode()) for name, text in files.items()}


def section(doc: dict[str, html.HtmlElement], abbrev: str) -> html.HtmlElement:
    found = [el for page in doc.values() for el in page.xpath(f'//section[@id="{abbrev}"]')]
    assert len(found) == 1, abbrev
    return found[0]


def status(sec: html.HtmlElement) -> str | None:
    labels = sec.xpath("./h2/span[contains(@class,'status')]/text()")
    return labels[0] if labels else None


def check_links(doc: dict[str, html.HtmlElement]) -> None:
    ids = {name: set(page.xpath("//@id")) for name, page in doc.items()}
    for name, page in doc.items():
        for href in page.xpath("//a/@href"):
            target, _, anchor = href.partition("#")
            target = target or name
            assert target in doc, f"{name}: link to missing page {href}"
            assert not anchor or anchor in ids[target], f"{name}: link to missing anchor {href}"


def test_history_pair_marks_breaking_and_renamed_messages() -> None:
    old, new = load(HISTORY / "9dee697-before.xml"), load(HISTORY / "9dee697-after.xml")
    doc = pages(render_compare(old, new))
    assert "changes.html" in doc
    keep = section(doc, "StationKeeping")
    assert status(keep) == "wire-breaking"
    # the old table has the three removed fields, the new one lacks them
    old_rows = keep.xpath(".//div[@class='old']//table//tr/td[2]/code/text()")
    new_rows = keep.xpath(".//div[@class='new']//table//tr/td[2]/code/text()")
    for gone in ("popup_period", "popup_duration", "flags"):
        assert gone in old_rows and gone not in new_rows
    ext = section(doc, "StationKeepingExtended")
    assert status(ext) == "wire-breaking"
    assert "KeepSafe -> StationKeepingExtended" in ext.text_content()
    # marked rows: the inserted field stands out in the new table
    assert ext.xpath(".//div[@class='new']//tr[@class='marked']/td[2]/code/text()") == ["flags"]
    # an unchanged message carries no mark and no side-by-side tables
    unchanged = section(doc, "Goto")
    assert status(unchanged) is None and not unchanged.xpath(".//div[@class='side-by-side']")
    changes = doc["changes.html"].text_content()
    assert "version not bumped" in changes
    check_links(doc)


def test_added_and_compatible_messages_are_marked() -> None:
    old, new = load(HISTORY / "881dc16-before.xml"), load(HISTORY / "881dc16-after.xml")
    doc = pages(render_compare(old, new))
    labels = {
        sec.get("id"): status(sec)
        for page in doc.values()
        for sec in page.xpath("//section[contains(@class,'message')]")
    }
    assert "added" in labels.values()
    assert "wire-compatible" in labels.values()
    assert "wire-breaking" not in labels.values()
    check_links(doc)


@pytest.mark.parametrize(
    ("variant", "label"),
    [
        ("doc_changed", "docs only"),
        ("field_type_changed", "wire-breaking"),
        ("enum_value_added", "wire-compatible"),
        ("message_added", "added"),
    ],
)
def test_each_status_is_shown(variant: str, label: str) -> None:
    old, new = load(DIFF / "base.xml"), load(DIFF / f"{variant}.xml")
    doc = pages(render_compare(old, new))
    shown = [
        status(s) for p in doc.values() for s in p.xpath("//section[contains(@class,'message')]")
    ]
    assert label in shown, (variant, shown)
    # and the changes page links to the changed message
    links = doc["changes.html"].xpath("//section[contains(@class,'change-section')]//h2/a/@href")
    assert links or label == "docs only" and doc["changes.html"].xpath("//table[@class='changes']")
    check_links(doc)


def test_removed_message_is_listed_on_the_changes_page() -> None:
    old, new = load(DIFF / "message_added.xml"), load(DIFF / "base.xml")
    doc = pages(render_compare(old, new))
    removed = doc["changes.html"].xpath("//section[contains(@class,'sec-removed')]")
    assert removed and "removed" in removed[0].text_content()


def test_lsts_versions_compare_and_plain_docs_stay_unmarked() -> None:
    old, new = load(IMC_5_4_30), load(IMC_5_4_31)
    doc = pages(render_compare(old, new))
    added = [
        s
        for name, p in doc.items()
        if name != "changes.html"
        for s in p.xpath("//section[contains(@class,'message') and contains(@class,'sec-added')]")
    ]
    assert len(added) == 11
    check_links(doc)
    plain = render_docs(new, "html")
    assert "changes.html" not in plain
    assert 'class="status' not in "".join(plain.values())


def test_cli_compare(tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "imcgen",
            "docs",
            "--spec",
            str(HISTORY / "9dee697-after.xml"),
            "--compare",
            str(HISTORY / "9dee697-before.xml"),
            "--out",
            str(out),
        ],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert (out / "changes.html").is_file()
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "imcgen",
            "docs",
            "--format",
            "md",
            "--compare",
            str(DIFF / "base.xml"),
            "--out",
            str(tmp_path / "md"),
        ],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 1 and "HTML only" in r.stderr


def test_a_sync_change_is_shown_on_the_index_page() -> None:
    old, new = load(DIFF / "base.xml"), load(DIFF / "sync_changed.xml")
    doc = pages(render_compare(old, new))
    index = doc["index.html"]
    box = index.xpath('//section[@id="header-changes"]')
    assert len(box) == 1
    text = " ".join(box[0].text_content().split())
    assert "sync_changed" in text and "sync 0xFE54 -> 0xFE55" in text
    assert box[0].xpath(".//span[contains(@class,'status')]/text()") == ["wire-breaking"]
    assert "Synchronization Number: 0xFE55" in " ".join(index.text_content().split())
    # the changes page has it too, under Header
    assert "sync_changed" in doc["changes.html"].text_content()
    check_links(doc)
    # no header change, no box; the plain docs have none either
    same = pages(render_compare(old, load(DIFF / "field_removed.xml")))
    assert not same["index.html"].xpath('//section[@id="header-changes"]')
    assert 'id="header-changes"' not in render_docs(new, "html")["index.html"]
