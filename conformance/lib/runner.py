"""The conformance runner's logic: corpus and random checks of every backend's
testee, the matrix, the failure lists. conformance/run is its command line."""

from __future__ import annotations

import fnmatch
import json
import shlex
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import corpus
import imcpy_adapter
import streams
from compare import canonical_text, first_byte_diff, message_diff, text_diff
from imcgen.spec import load
from imcgen.spec.model import Spec
from randmsg import RandomMessages
from refcodec import Codec, CodecError, complete
from results import Result, unsupported
from testee import NoReply, Testee

ROOT = Path(__file__).resolve().parents[2]
BACKENDS_DIR = ROOT / "conformance" / "backends"
PEERS_DIR = ROOT / "conformance" / "peers"
FAILURES_DIR = ROOT / "conformance" / "failures"
SHARED = ROOT.parent / "shared" / "imc"
DEFAULT_SPECS = [
    ROOT / "spec" / "IMC.xml",
    ROOT / "spec" / "tests" / "edge.xml",
    SHARED / "IMC-5.4.30.xml",
    SHARED / "IMC-5.4.31.xml",
]
CHECKS = ("decode", "json", "re-encode", "encode", "rejects", "random", "stream")
BATCH = 400
#: the row of imcpy's serializer called in-process, on every spec where a message
#: has the layout it has in 5.4.30 (the `imcpy` row is its testee, on 5.4.30 only)
IMCPY_SERIALIZER = "imcpy-serializer"


def discover_backends() -> list[str]:
    return [
        p.stem.replace("_", "-")
        for p in sorted(BACKENDS_DIR.glob("*.py"))
        if not p.stem.startswith("_")
    ]


def discover_peers() -> list[str]:
    """Outside implementations with a testee adapter: conformance/peers/<name>.py."""
    return [
        p.stem.replace("_", "-")
        for p in sorted(PEERS_DIR.glob("*.py"))
        if not p.stem.startswith("_")
    ]


def peer_module(name: str) -> Any:
    """conformance/peers/<name>.py: applies(spec) -> bool, argv(spec_path) -> testee
    command, DESCRIPTION."""
    import importlib.util

    path = PEERS_DIR / f"{name.replace('-', '_')}.py"
    specmod = importlib.util.spec_from_file_location(f"conformance_peer_{path.stem}", path)
    assert specmod and specmod.loader
    mod = importlib.util.module_from_spec(specmod)
    specmod.loader.exec_module(mod)
    return mod


class FailureList:
    """A row's known failures, one per line with `# reason` after it:

    - a case id (all its checks) or `case:check`: that result must fail; if it
      passes, that is a miss (the list cannot go stale);
    - a pattern of either with `*` (fnmatch), optionally followed by `~ TEXT`: every
      failing result it matches (and whose detail holds TEXT) is expected; passing
      results it matches are plain passes; a pattern that matches no failure of a
      spec the run covered is stale (an error). `~ TEXT` pins a pattern to one
      cause (`random/IMC-5.4.30/*:random ~ DUNE::IMC::Boolean`).
    """

    def __init__(self, entries: dict[str, str] | None = None, path: Path | None = None) -> None:
        self.entries: dict[str, str] = dict(entries or {})  # line -> reason
        self.path = path
        self.hits: dict[str, int] = {}  # pattern -> failures it matched

    @classmethod
    def load(cls, path: Path) -> FailureList:
        entries: dict[str, str] = {}
        if path.exists():
            for line in path.read_text(encoding="utf-8").splitlines():
                entry, _, reason = line.partition("#")
                entry = entry.strip()
                if entry:
                    entries[entry] = reason.strip()
        return cls(entries, path)

    @classmethod
    def of(cls, listed: FailureList | set[str] | None) -> FailureList:
        if isinstance(listed, FailureList):
            return listed
        return cls(dict.fromkeys(listed or (), ""))

    @staticmethod
    def is_pattern(entry: str) -> bool:
        return "*" in entry or "~" in entry

    @property
    def patterns(self) -> list[str]:
        return [e for e in self.entries if self.is_pattern(e)]

    def match(self, keys: set[str], failure: str | None) -> str | None:
        """The entry that lists a result known by these keys (failure: its detail,
        None when it passed), or None. Patterns list failures only."""
        for k in keys:
            if k in self.entries:
                return k
        if failure is None:
            return None
        for p in self.patterns:
            where, _, text = p.partition("~")
            where, text = where.strip(), text.strip()
            if text and text not in failure:
                continue
            if any(fnmatch.fnmatchcase(k, where) for k in keys):
                return p
        return None


def load_failure_list(backend: str) -> FailureList:
    return FailureList.load(FAILURES_DIR / f"{backend}.txt")


def spec_label(spec: Spec, path: Path) -> str:
    d = corpus.corpus_dir_for(path)
    return d.name if d is not None else path.stem


@dataclass
class Run:
    results: list[Result] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)  # a testee that would not start, ...

    #: row -> what it is (a backend, an outside implementation, a command)
    rows: dict[str, str] = field(default_factory=dict)
    #: row -> its failure list
    failure_lists: dict[str, FailureList] = field(default_factory=dict)
    #: row -> the spec labels it ran on
    ran: dict[str, list[str]] = field(default_factory=dict)
    #: spec label -> {path, name, version, md5, wire_fingerprint, messages, corpus, corpus_version, vectors}
    specs: dict[str, dict[str, Any]] = field(default_factory=dict)

    def add(self, r: Result, listed: FailureList | set[str]) -> None:
        # a vector's id lists all its checks, its /strict and /minimal ones too
        base = r.case.rsplit("/", 1)[0] if r.case.endswith(("/strict", "/minimal")) else r.case
        if r.na:
            self.results.append(r)
            return
        fl = FailureList.of(listed) if isinstance(listed, set) else listed
        keys = {r.case, base, f"{r.case}:{r.check}", f"{base}:{r.check}"}
        entry = fl.match(keys, None if r.ok else r.detail)
        r.expected_fail = entry is not None
        if entry is not None and fl.is_pattern(entry):
            fl.hits[entry] = fl.hits.get(entry, 0) + 1
        self.results.append(r)

    @property
    def misses(self) -> list[Result]:
        return [r for r in self.results if r.miss]

    def matrix(self) -> dict[str, dict[str, dict[str, dict[str, int]]]]:
        """spec -> row -> check -> {passed, total, expected_fail, misses}"""
        out: dict[str, dict[str, dict[str, dict[str, int]]]] = {}
        for r in self.results:
            cell = (
                out.setdefault(r.spec, {})
                .setdefault(r.row, {})
                .setdefault(
                    r.check, {"passed": 0, "total": 0, "expected_fail": 0, "misses": 0, "na": 0}
                )
            )
            if r.na:
                cell["na"] += 1
                continue
            cell["total"] += 1
            cell["passed"] += r.ok
            cell["expected_fail"] += r.expected_fail and not r.ok
            cell["misses"] += r.miss
        return out


def _reply_error(reply: dict[str, Any] | NoReply) -> str:
    if isinstance(reply, NoReply):
        return reply.why
    if not reply.get("ok"):
        return f"error {reply.get('error')}: {str(reply.get('detail', ''))[:100]}"
    return ""


def _hex_diff(reply: dict[str, Any] | NoReply, want: bytes) -> str:
    """'' when the reply is ok and its hex is want; else what is wrong."""
    err = _reply_error(reply)
    if err:
        return err
    assert isinstance(reply, dict)
    try:
        got = bytes.fromhex(reply.get("hex", ""))
    except (TypeError, ValueError):
        return f"reply hex is not hex: {str(reply.get('hex'))[:40]!r}"
    at = first_byte_diff(got, want)
    if at is None:
        return ""
    return (
        f"bytes differ at offset {at} (got {got[at : at + 8].hex() or 'end'}, want {want[at : at + 8].hex() or 'end'};"
        f" {len(got)} vs {len(want)} bytes)"
    )


def _result(row: str, spec: str, check: str, case: str, err: str, na: str = "") -> Result:
    """A check's result: passed when err is '', not applicable when na says why."""
    if na:
        return Result(row, spec, check, case, False, na, na=True)
    return Result(row, spec, check, case, not err, err)


def _json_result(
    row: str, label: str, case: str, spec: Spec, want: dict[str, Any], d: dict[str, Any] | NoReply
) -> Result:
    """The "json" column: the decode reply's "json", the testee's own canonical text
    of the message, is byte for byte the reference text of the expected message
    (not applicable for a testee that sends none: the peers, an outside testee; nor
    when the decode failed, which the decode column counts)."""
    if _reply_error(d):
        return _result(row, label, "json", case, "", "not applicable: the decode failed")
    assert isinstance(d, dict)
    if "json" not in d:
        return _result(
            row, label, "json", case, "", "not applicable: the testee sends no JSON text"
        )
    return _result(row, label, "json", case, text_diff(canonical_text(spec, want), d["json"]))


def _batched(t: Testee, reqs: list[Any]) -> list[dict[str, Any] | NoReply]:
    out: list[dict[str, Any] | NoReply] = []
    for i in range(0, len(reqs), BATCH):
        out.extend(t.request_batch(reqs[i : i + BATCH]))
    return out


def check_corpus(
    run: Run, t: Testee, spec: Spec, label: str, vectors: list[dict[str, Any]], listed: FailureList
) -> None:
    row = t.backend
    pos = [v for v in vectors if "error" not in v]
    neg = [v for v in vectors if "error" in v]

    # decode, then re-encode what the testee decoded, and encode the expected JSON
    dec = _batched(t, [{"op": "decode", "hex": v["bin"].hex()} for v in pos])
    reenc_reqs = []
    for v, r in zip(pos, dec):
        m = r.get("message") if isinstance(r, dict) and r.get("ok") else None
        reenc_reqs.append(
            {"op": "encode", "message": m if m is not None else {}, "byte_order": v["byte_order"]}
        )
    reenc = _batched(t, reenc_reqs)
    enc = _batched(
        t, [{"op": "encode", "message": v["message"], "byte_order": v["byte_order"]} for v in pos]
    )
    for v, d, re_, e in zip(pos, dec, reenc, enc):
        case = v["case"]
        err = _reply_error(d)
        if not err:
            assert isinstance(d, dict)
            err = message_diff(spec, v["message"], d.get("message")) or ""
        run.add(_result(row, label, "decode", case, err, unsupported(d)), listed)
        run.add(_json_result(row, label, case, spec, v["message"], d), listed)
        if isinstance(d, dict) and d.get("ok"):
            rerr = _hex_diff(re_, v["bin"])
        else:
            rerr = f"decode failed: {_reply_error(d)}"
        run.add(_result(row, label, "re-encode", case, rerr, unsupported(d, re_)), listed)
        eerr = _hex_diff(e, v["bin"])
        run.add(_result(row, label, "encode", case, eerr, unsupported(e)), listed)

    # strict decoding accepts every packet without leftover bytes, and means the same
    exact = [v for v in pos if "extra" not in v["message"]]
    reqs_strict = [{"op": "decode", "hex": v["bin"].hex(), "strict": True} for v in exact]
    for v, d in zip(exact, _batched(t, reqs_strict)):
        err = _reply_error(d)
        if not err:
            assert isinstance(d, dict)
            err = message_diff(spec, v["message"], d.get("message")) or ""
        run.add(_result(row, label, "decode", v["case"] + "/strict", err, unsupported(d)), listed)

    # a message with nothing set: missing header values and fields take DUNE's
    # defaults (0, empty, null, whatever the spec's `value`), as in defaults-*
    minimal = [v for v in pos if v["case"].split("/", 1)[1].startswith("defaults-")]
    reqs_min = [{"op": "encode", "message": {"abbrev": v["message"]["abbrev"]}} for v in minimal]
    for v, e in zip(minimal, _batched(t, reqs_min)):
        eerr = _hex_diff(e, v["bin"])
        run.add(_result(row, label, "encode", v["case"] + "/minimal", eerr, unsupported(e)), listed)

    reqs: list[Any] = []
    for v in neg:
        if v["op"] == "encode":
            reqs.append({"op": "encode", "message": v["message"], "byte_order": v["byte_order"]})
        else:
            req: dict[str, Any] = {"op": "decode", "hex": v["bin"].hex()}
            if v["strict"]:
                req["strict"] = True
            reqs.append(req)
    for v, r in zip(neg, _batched(t, reqs)):
        if isinstance(r, NoReply):
            err = r.why
        elif r.get("ok"):
            err = f"accepted; expected error {v['error']}"
        elif r.get("error") != v["error"]:
            err = f"error {r.get('error')}, expected {v['error']}"
        else:
            err = ""
        run.add(_result(row, label, "rejects", v["case"], err, unsupported(r)), listed)


def random_messages(spec: Spec, n: int, seed: int) -> list[tuple[str, dict[str, Any], str, bytes]]:
    """(case id, message, byte order, reference bytes) for n random messages of
    every message. Even-numbered ones keep to what imcpy can express (ASCII
    plaintext, no null list elements); odd ones use any bytes, and every fourth
    is big-endian."""
    safe = RandomMessages(spec, seed, imcpy_safe=True)
    wild = RandomMessages(spec, seed, imcpy_safe=False)
    codec = Codec(spec)
    out = []
    for msg in spec.messages:
        for i in range(n):
            m = (safe if i % 2 == 0 else wild).message(msg, i)
            order = "big" if i % 4 == 3 else "little"
            try:
                data = codec.encode(m, order)
            except CodecError:
                continue  # too long for a packet: cannot happen with the small sizes used
            out.append((f"{msg.abbrev}/{i}", complete(spec, m), order, data))
    return out


def check_random(
    run: Run,
    t: Testee,
    spec: Spec,
    label: str,
    cases: list[tuple[str, dict[str, Any], str, bytes]],
    listed: FailureList,
) -> dict[str, str]:
    """Each random message encoded by the testee (== the reference bytes) and the
    reference bytes decoded by it (== the message). Returns case -> testee hex."""
    enc = _batched(t, [{"op": "encode", "message": m, "byte_order": o} for _, m, o, _ in cases])
    dec = _batched(t, [{"op": "decode", "hex": b.hex()} for _, _, _, b in cases])
    hexes = {}
    for (cid, m, _, data), e, d in zip(cases, enc, dec):
        case = f"random/{label}/{cid}"
        err = _hex_diff(e, data)
        if err:
            err = "encode: " + err
        else:
            assert isinstance(e, dict)
            hexes[cid] = e["hex"]
            derr = _reply_error(d)
            if not derr:
                assert isinstance(d, dict)
                derr = message_diff(spec, m, d.get("message")) or ""
            err = "decode: " + derr if derr else ""
        run.add(_result(t.backend, label, "random", case, err, unsupported(e, d)), listed)
    return hexes


def check_imcpy(
    run: Run,
    spec: Spec,
    label: str,
    vectors: list[dict[str, Any]],
    cases: list[tuple[str, dict[str, Any], str, bytes]],
    imcpy_spec: Spec,
) -> None:
    """imcpy's bytes for every corpus vector and random message it can express."""
    codec = Codec(spec)
    skipped: dict[str, int] = {}

    def one(check: str, case: str, m: dict[str, Any]) -> None:
        if not imcpy_adapter.same_layout(spec, imcpy_spec, m):
            return
        m = dict(m)
        m.pop("extra", None)
        try:
            got = imcpy_adapter.serialize(spec, m)
        except imcpy_adapter.Unsupported as e:
            skipped[str(e)] = skipped.get(str(e), 0) + 1
            return
        want = codec.encode(m, "little")
        at = first_byte_diff(got, want)
        detail = "" if at is None else f"imcpy's bytes differ at offset {at}"
        run.add(Result(IMCPY_SERIALIZER, label, check, case, at is None, detail), set())

    for v in vectors:
        if "error" not in v:
            one("encode", v["case"], v["message"])
    for cid, m, _, _ in cases:
        one("random", f"random/{label}/{cid}", m)
    if skipped:
        run.notes.append(
            f"{label}: imcpy cannot express {sum(skipped.values())} messages: {skipped}"
        )


@dataclass
class RowSpec:
    """One row of the matrix: a name, what it is, how to start its testee for a
    spec, and its failure list."""

    name: str
    what: str
    #: the testee's command; `{spec}` is replaced by the spec's path (and IMC_SPEC
    #: is set to it). None: conformance/testee --backend NAME --spec PATH.
    command: list[str] | None = None
    failures: FailureList = field(default_factory=FailureList)
    #: only for specs where this says yes (a peer built for one spec)
    applies: Any = None
    #: the testee's working folder (None: the runner's own)
    cwd: Path | None = ROOT

    def argv(self, spec_path: Path) -> list[str] | None:
        if self.command is None:
            return None
        return [a.replace("{spec}", str(spec_path)) for a in self.command]


def backend_row(b: str, failures: FailureList | set[str] | None = None) -> RowSpec:
    fl = FailureList.of(failures) if failures is not None else load_failure_list(b)
    return RowSpec(b, "imcgen backend", None, fl)


def peer_row(name: str, failures: Path | None = None) -> RowSpec:
    mod = peer_module(name)
    return RowSpec(
        name,
        str(mod.DESCRIPTION),
        list(mod.command()),
        FailureList.load(failures or FAILURES_DIR / f"{name}.txt"),
        mod.applies,
    )


def command_row(name: str, command: str, failures: Path | None = None) -> RowSpec:
    fl = FailureList.load(failures) if failures else FailureList()
    return RowSpec(name, f"testee command: {command}", shlex.split(command), fl, cwd=None)


def spec_info(spec: Spec, path: Path) -> dict[str, Any]:
    from imcgen.spec.fingerprint import spec_fingerprint

    d = corpus.corpus_dir_for(path)
    return {
        "path": str(path),
        "name": spec.name,
        "version": spec.version,
        "md5": spec.md5,
        "wire_fingerprint": spec_fingerprint(spec),
        "messages": len(spec.messages),
        "corpus": d.name if d is not None else None,
        "corpus_version": corpus.corpus_version(d) if d is not None and d.is_dir() else None,
    }


def run_all(
    specs: list[Path],
    backends: list[str],
    n_random: int,
    seed: int,
    reply_timeout: float = 10.0,
    use_imcpy: bool = True,
    log: Any = print,
    argv_for: dict[str, list[str]] | None = None,
    failure_lists: dict[str, set[str]] | None = None,
    extra_rows: list[RowSpec] | None = None,
) -> Run:
    """Run every check; argv_for gives a backend's testee command (default:
    conformance/testee --backend B --spec PATH, with PATH appended to a given one),
    failure_lists its known misses (default: conformance/failures/<B>.txt);
    extra_rows are more testees (outside implementations, testee commands), each
    run on the specs it applies to."""
    rows = []
    for b in backends:
        row = backend_row(b, (failure_lists or {}).get(b))
        if argv_for and b in argv_for:
            row.command = [*argv_for[b], "{spec}"]
        rows.append(row)
    rows += extra_rows or []
    return run_rows(specs, rows, n_random, seed, reply_timeout, use_imcpy, log)


def run_rows(
    specs: list[Path],
    rows: list[RowSpec],
    n_random: int,
    seed: int,
    reply_timeout: float = 10.0,
    use_imcpy: bool = True,
    log: Any = print,
) -> Run:
    """Every row's testee over every spec it applies to: corpus and random checks."""
    run = Run()
    imcpy_spec = None
    if use_imcpy and imcpy_adapter.available():
        p = SHARED / "IMC-5.4.30.xml"
        if p.exists():
            imcpy_spec = load(p)
            if imcpy_adapter.imcpy_md5() != imcpy_spec.md5:
                run.errors.append(
                    "imcpy is not built from ../shared/imc/IMC-5.4.30.xml; imcpy checks off"
                )
                imcpy_spec = None
    elif use_imcpy:
        run.notes.append("imcpy is not installed: no imcpy checks")
    ran: dict[str, set[str]] = {}  # row -> spec labels it ran on
    for row in rows:
        run.rows[row.name] = row.what
        run.failure_lists[row.name] = row.failures
    for path in specs:
        path = path.resolve()
        spec = load(path)
        label = spec_label(spec, path)
        run.specs[label] = spec_info(spec, path)
        d = corpus.corpus_dir_for(path)
        vectors = corpus.load_vectors(d) if d is not None and d.is_dir() else []
        run.specs[label]["vectors"] = len(vectors)
        if not vectors:
            run.notes.append(
                f"{label}: no corpus for this spec (MD5 {spec.md5}): random checks only"
            )
        cases = random_messages(spec, n_random, seed)
        log(f"{label}: {len(vectors)} vectors, {len(cases)} random messages")
        hexes_by_backend: dict[str, dict[str, str]] = {}
        for row in rows:
            if row.applies is not None and not row.applies(spec):
                continue
            ran.setdefault(row.name, set()).add(label)
            run.ran.setdefault(row.name, []).append(label)
            b = row.name
            t0 = time.monotonic()
            argv = row.argv(path)
            t = Testee(
                b,
                path,
                reply_timeout=reply_timeout,
                argv=argv,
                env={"IMC_SPEC": str(path)},
                cwd=row.cwd,
            )
            info = t.start()
            if isinstance(info, NoReply) or not info.get("ok"):
                why = info.why if isinstance(info, NoReply) else str(info)
                run.errors.append(
                    f"{b} on {label}: the testee did not start: {why}\n{t.stderr_tail()}"
                )
                t.stop()
                continue
            if info.get("spec_md5") != spec.md5:
                run.errors.append(
                    f"{b} on {label}: testee reports spec_md5 {info.get('spec_md5')}, not {spec.md5}"
                )
            try:
                check_corpus(run, t, spec, label, vectors, row.failures)
                hexes_by_backend[b] = check_random(run, t, spec, label, cases, row.failures)
                streams.check_streams(run, t, spec, label, row.failures)  # the "stream" column
                if t.restarts:
                    run.errors.append(
                        f"{b} on {label}: the testee was restarted {t.restarts} times"
                    )
            finally:
                t.stop()
            log(f"  {b}: {time.monotonic() - t0:.1f} s")
        if len(hexes_by_backend) > 1:
            common = set.intersection(*(set(h) for h in hexes_by_backend.values()))
            agree = sum(1 for c in common if len({h[c] for h in hexes_by_backend.values()}) == 1)
            run.notes.append(
                f"{label}: testees agree byte-for-byte on {agree}/{len(cases)} random messages"
            )
        if imcpy_spec is not None:
            run.rows.setdefault(
                IMCPY_SERIALIZER, "DUNE's serializer through imcpy, called in-process (encode only)"
            )
            run.ran.setdefault(IMCPY_SERIALIZER, []).append(label)
            check_imcpy(run, spec, label, vectors, cases, imcpy_spec)
    for row in rows:
        for p in row.failures.patterns:
            if not any(f"{label}/" in p for label in ran.get(row.name, ())):
                continue  # about a spec this run left out
            if not row.failures.hits.get(p):
                run.errors.append(f"{row.name}: failure list pattern {p!r} matched no failure")
    return run


def format_matrix(run: Run, max_failures: int = 10) -> str:
    lines = []
    mx = run.matrix()
    for spec, rows in mx.items():
        lines.append(f"\n{spec}")
        width = max(len(r) for r in rows) + 2
        lines.append(" " * width + "".join(f"{c:>24}" for c in CHECKS))
        for row, cells in rows.items():
            txt = []
            for c in CHECKS:
                cell = cells.get(c)
                if cell is None:
                    txt.append(f"{'-':>24}")
                    continue
                s = f"{cell['passed']}/{cell['total']}"
                if cell["expected_fail"]:
                    s += f" ({cell['expected_fail']}xf)"
                if cell["na"]:
                    s += f" ({cell['na']}na)"
                if cell["misses"]:
                    s += " !"
                txt.append(f" {s:>23}")
            lines.append(f"{row:<{width}}" + "".join(txt))
    misses = run.misses
    if misses:
        lines.append(f"\n{len(misses)} misses; the first {min(max_failures, len(misses))}:")
        for r in misses[:max_failures]:
            what = "listed as failing but passes" if r.ok else r.detail
            lines.append(f"  [{r.row} {r.check}] {r.case}: {what}")
    for n in run.notes:
        lines.append(f"note: {n}")
    for e in run.errors:
        lines.append(f"error: {e}")
    lines.append("\nOK" if run_ok(run) else "\nFAILED")
    return "\n".join(lines)


def run_ok(run: Run) -> bool:
    return not run.misses and not run.errors and bool(run.results)


def to_json(run: Run, seconds: float, argv: dict[str, Any]) -> str:
    misses = run.misses
    doc = {
        "ok": run_ok(run),
        "seconds": round(seconds, 1),
        "args": argv,
        "matrix": run.matrix(),
        "misses": len(misses),
        "first_misses": [
            {
                "row": r.row,
                "spec": r.spec,
                "check": r.check,
                "case": r.case,
                "passed": r.ok,
                "detail": r.detail,
            }
            for r in misses[:100]
        ],
        "notes": run.notes,
        "errors": run.errors,
    }
    return json.dumps(doc, indent=1) + "\n"
