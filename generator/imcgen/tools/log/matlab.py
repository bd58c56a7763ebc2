"""A log as a MATLAB file: ``imcgen log export --format mat``.

The layout of Neptus's MatExporter: one struct per message type, named by the
message's abbrev, whose fields are columns, one row per message, in the log's order:

- ``timestamp`` (double, s since the epoch), ``src``, ``src_ent``, ``dst``, ``dst_ent``
  (double), and ``src_name`` / ``src_ent_name`` (char matrices, a row a message padded
  with blanks, as ``cellstr`` takes them: the Announce
  name of the system and the EntityInfo label of the entity, blank where the log has
  none);
- one column per IMC field, named by its abbrev: numbers as double (int64 and
  uint64 fields keep their own class: a double would round them); enumerations as
  their value names (a char matrix likewise; a value the spec does not name as its
  number); bitfields as their values (double) with the names of their bits in
  ``<Message>.bitfields.<field>`` (``value``, ``name``: one row per bit); plaintext as char; rawdata
  as uint8 row vectors; inline messages and message-lists as their canonical JSON text.

and one struct ``imc_log`` (the log's path, its spec's version and MD5, the systems
and entities by name). Written by ``scipy.io.savemat`` in MATLAB's v5 format
(compressed, field names up to 63 characters); v5 holds at most 2 GB a variable, so a
bigger export stops with an error that says how to cut it
(``pip install 'imcgen[mat]'``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from imcgen.tools.log import geodesy
from imcgen.tools.log import reader as lib

MAT_HINT = "mat export needs scipy: pip install 'imcgen[mat]'"
#: what one variable of a v5 file may hold (its size is a 32-bit count of bytes)
V5_LIMIT = (1 << 31) - (1 << 20)
HEADER = ("timestamp", "src", "src_ent", "dst", "dst_ent")


def _sio() -> Any:
    try:
        import scipy.io
    except ImportError:
        raise lib.LogCommandError(MAT_HINT) from None
    return scipy.io


def cellstr(np: Any, values: Any) -> Any:
    """A column cell array of char (an object array of str)."""
    out = np.empty((len(values), 1), dtype=object)
    for i, v in enumerate(values):
        out[i, 0] = str(v)
    return out


def charmat(np: Any, values: Any) -> Any:
    """A char matrix, one row a value, padded with blanks (MATLAB's ``cellstr`` strips
    them): one array where a cell array would cost a matrix header a row."""
    return np.array([str(v) for v in values], dtype=str)


def _bytes_of(np: Any, v: Any) -> int:
    if isinstance(v, dict):
        return sum(_bytes_of(np, x) for x in v.values())
    a = np.asarray(v)
    if a.dtype == object:
        return sum(_bytes_of(np, x) + 64 for x in a.ravel())
    return int(a.nbytes)


def message_struct(
    np: Any,
    table: Any,
    spec_fields: dict[str, Any],
    systems: dict[int, str],
    entities: dict[tuple[int, int], str],
) -> dict[str, Any]:
    """One message's table as the fields of its struct."""
    s: dict[str, Any] = {}
    for k in HEADER:
        s[k] = np.asarray(table[k], dtype=np.float64).reshape(-1, 1)
    src = np.asarray(table["src"]).tolist()
    ent = np.asarray(table["src_ent"]).tolist()
    s["src_name"] = charmat(np, [systems.get(a, "") for a in src])
    s["src_ent_name"] = charmat(
        np, [entities.get((a, b), "") for a, b in zip(src, ent, strict=True)]
    )
    bits: dict[str, Any] = {}
    for name in table.names:
        if name in HEADER:
            continue
        col = table[name]
        kind = spec_fields.get(name)
        if name in table.enums and kind == "enum":
            names = table.enums[name]
            s[name] = charmat(np, [names.get(int(v), str(int(v))) for v in col])
        elif getattr(col, "dtype", None) is not None and col.dtype.kind in "iuf":
            if col.dtype.kind in "iu" and col.dtype.itemsize == 8:
                s[name] = np.asarray(col).reshape(-1, 1)
            else:
                s[name] = np.asarray(col, dtype=np.float64).reshape(-1, 1)
            if name in table.enums and kind == "bitfield":
                pairs = sorted(table.enums[name].items())
                bits[name] = {
                    "value": np.array([float(v) for v, _ in pairs]).reshape(-1, 1),
                    "name": cellstr(np, [n for _, n in pairs]),
                }
        else:
            s[name] = _objects(np, col)
    if bits:
        s["bitfields"] = bits
    return s


def _objects(np: Any, col: Any) -> Any:
    out = np.empty((len(col), 1), dtype=object)
    for i, v in enumerate(col):
        if isinstance(v, bytes):
            out[i, 0] = np.frombuffer(v, dtype=np.uint8).reshape(1, -1)
        elif isinstance(v, str):
            out[i, 0] = lib.text_cell(v)
        elif v is None:
            out[i, 0] = "null"
        elif isinstance(v, list):
            out[i, 0] = json.dumps(
                [
                    None if x is None else {"abbrev": x.ABBREV, "fields": x.to_dict()["fields"]}
                    for x in v
                ]
            )
        else:
            out[i, 0] = json.dumps({"abbrev": v.ABBREV, "fields": v.to_dict()["fields"]})
    return out


def export_mat(
    log: Path,
    out: Path,
    spec: Path | None = None,
    messages: list[str] | None = None,
    filters: dict[str, Any] | None = None,
) -> list[str]:
    """One log into one .mat file; the warnings."""
    sio = _sio()
    np = geodesy.need_numpy()
    filters = {k: v for k, v in (filters or {}).items() if v is not None}
    pkg, reader = lib.open_log(log, spec)
    imc = pkg.module
    warnings: list[str] = []
    mdict: dict[str, Any] = {}
    try:
        reader.load()
        systems = lib.system_name(reader, imc)
        entities: dict[tuple[int, int], str] = {}
        info = getattr(imc, "EntityInfo", None)
        if info is not None:
            for m in reader.messages(info):
                if isinstance(m, info):
                    entities[(m.src, m.id)] = m.label
        kinds_all = _all_kinds(reader)
        for name in lib.message_names(reader, messages):
            table = reader.table(name, **filters)
            if not len(table):
                continue
            mdict[name] = message_struct(np, table, kinds_all.get(name, {}), systems, entities)
    except pkg.lsf.LogError as e:
        raise lib.LogCommandError(f"{log}: {e}") from None
    warnings += [f"{log}: {p}" for p in reader.problems]
    ls = reader.log_spec
    mdict["imc_log"] = {
        "path": str(log),
        "spec_version": ls.version if ls is not None else imc.SPEC_VERSION,
        "spec_md5": ls.md5 if ls is not None else imc.SPEC_MD5,
        "system_id": np.array([float(k) for k in sorted(systems)]).reshape(-1, 1),
        "system_name": cellstr(np, [systems[k] for k in sorted(systems)]),
        "entity_system": np.array([float(s) for s, _ in sorted(entities)]).reshape(-1, 1),
        "entity_id": np.array([float(e) for _, e in sorted(entities)]).reshape(-1, 1),
        "entity_label": cellstr(np, [entities[k] for k in sorted(entities)]),
    }
    for name, v in mdict.items():
        size = _bytes_of(np, v)
        if size > V5_LIMIT:
            raise lib.LogCommandError(
                f"{log}: {name} would take {size / 2**30:.1f} GiB, more than a MATLAB v5 "
                "variable holds (2 GiB): cut the log with --from/--to, --src or -m"
            )
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        with tmp.open("wb") as f:
            sio.savemat(f, mdict, format="5", long_field_names=True, do_compression=True)
        tmp.replace(out)
    finally:
        tmp.unlink(missing_ok=True)
    return warnings


def _all_kinds(reader: Any) -> dict[str, dict[str, str]]:
    """message -> field -> "enum" | "bitfield", from the log's spec."""
    ls = reader.log_spec
    out: dict[str, dict[str, str]] = {}
    if ls is None:
        return out
    import xml.etree.ElementTree as ET

    root = ET.fromstring(ls.xml)
    bitdefs = {d.get("abbrev") for d in root.findall("bitfields/def")}
    for m in root.iter("message"):
        kinds: dict[str, str] = {}
        for f in m.findall("field"):
            unit = f.get("unit", "")
            if f.get("bitfield-def") in bitdefs or unit == "Bitfield":
                kinds[f.get("abbrev", "")] = "bitfield"
            elif f.get("enum-def") or unit == "Enumerated":
                kinds[f.get("abbrev", "")] = "enum"
        if kinds:
            out[m.get("abbrev", "")] = kinds
    return out
