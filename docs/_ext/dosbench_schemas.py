"""The JSON documents' reference: every ``*.json`` JSON Schema of a directory as a table.

Pure Python (no Sphinx). :func:`render` gives the MyST text of
``docs/reference/json-documents.md``: one section per schema (its ``title`` and
``description``) with a table of keys: path, type, required, description. Paths are dotted;
``[]`` is an array's items, ``*`` the values of an object's ``additionalProperties``;
``$ref`` is followed once per path, within a file (``#/$defs/...``) and into the other
schemas of the directory by their ``$id`` (``.../common.json#/$defs/...``).
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["rows", "render"]


#: The schemas of the directory being rendered, by ``$id`` (:func:`render` fills it), so a
#: ``$ref`` into another file (``common.json#/$defs/...``) is followed too.
_REGISTRY: dict[str, dict] = {}


def _absolutize(node, base: str):
    """``node`` with its relative ``#/...`` references made absolute against ``base``."""
    if isinstance(node, dict):
        return {k: (base + v if k == "$ref" and isinstance(v, str) and v.startswith("#") else
                    _absolutize(v, base)) for k, v in node.items()}
    if isinstance(node, list):
        return [_absolutize(v, base) for v in node]
    return node


def _target(ref: str, root: dict):
    base, _, fragment = ref.partition("#")
    doc = root if not base else _REGISTRY.get(base)
    if doc is None:
        return {}
    target = doc
    for part in fragment.lstrip("/").split("/") if fragment.strip("/") else []:
        target = target.get(part, {}) if isinstance(target, dict) else {}
    return target


def _resolve(schema: dict, root: dict) -> dict:
    seen = set()
    while isinstance(schema, dict) and isinstance(schema.get("$ref"), str):
        ref = schema["$ref"]
        if ref in seen:
            break
        seen.add(ref)
        target = _target(ref, root)
        schema = {**target, **{k: v for k, v in schema.items() if k != "$ref"}}
    return schema if isinstance(schema, dict) else {}


def _type(schema: dict, root: dict) -> str:
    schema = _resolve(schema, root)
    if "const" in schema:
        return f"const {json.dumps(schema['const'])}"
    if "enum" in schema:
        return "one of " + ", ".join(json.dumps(v) for v in schema["enum"])
    for key in ("oneOf", "anyOf"):
        if key in schema:
            return " or ".join(_type(s, root) for s in schema[key])
    kind = schema.get("type")
    if isinstance(kind, list):
        kind = " or ".join(kind)
    if kind == "array" and "items" in schema and isinstance(schema["items"], dict):
        return f"array of {_type(schema['items'], root)}"
    return kind or "any"


def _describe(schema: dict) -> str:
    title, text = schema.get("title", ""), schema.get("description", "")
    return f"{title}: {text}" if title and text else title or text


def rows(schema: dict) -> list[tuple[str, str, bool, str]]:
    """``(path, type, required, description)`` of every key the schema describes."""
    out: list[tuple[str, str, bool, str]] = []

    def walk(node: dict, prefix: str, depth: int, refs: frozenset) -> None:
        if depth > 12:
            return
        ref = node.get("$ref") if isinstance(node, dict) else None
        if ref in refs:
            return
        refs = refs | {ref} if ref else refs
        node = _resolve(node, schema)
        required = set(node.get("required", []))
        for name, sub in node.get("properties", {}).items():
            path = f"{prefix}.{name}" if prefix else name
            resolved = _resolve(sub, schema)
            out.append((path, _type(sub, schema), name in required, _describe(resolved)))
            walk(sub, path, depth + 1, refs)
            items = resolved.get("items")
            if isinstance(items, dict):
                walk(items, path + "[]", depth + 1, refs)
        extra = node.get("additionalProperties")
        if isinstance(extra, dict):
            path = f"{prefix}.*" if prefix else "*"
            resolved = _resolve(extra, schema)
            out.append((path, _type(extra, schema), False, _describe(resolved)))
            walk(extra, path, depth + 1, refs)
        for key in ("oneOf", "anyOf", "allOf"):
            for sub in node.get(key, []):
                walk(sub, prefix, depth + 1, refs)

    walk(schema, "", 0, frozenset())
    if not schema.get("properties"):                 # a file of shared definitions
        for name, sub in schema.get("$defs", {}).items():
            path = f"$defs.{name}"
            resolved = _resolve(sub, schema)
            out.append((path, _type(sub, schema), False, _describe(resolved)))
            walk(sub, path, 1, frozenset())
    seen, unique = set(), []
    for row in out:
        if row[0] not in seen:
            seen.add(row[0])
            unique.append(row)
    return unique


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def render(directory: Path, shown_as: str = "verify/schemas/") -> str:
    """The MyST page of every schema in ``directory`` (a short note when there is none)."""
    lines = ["# JSON documents", "",
             "The `--json` outputs and the JSON files `dosbench` reads are described by JSON "
             f"Schemas (draft 2020-12) in `{shown_as}`; this page is rendered from them at every "
             "build. A path's `[]` is an array's items, `*` any key of an object.", ""]
    files = sorted(directory.glob("*.json")) if directory.is_dir() else []
    if not files:
        lines += ["No schemas found (`" + shown_as + "` has none in this checkout).", ""]
        return "\n".join(lines)
    loaded = []
    _REGISTRY.clear()
    for path in files:
        schema = json.loads(path.read_text(encoding="utf-8"))
        if isinstance(schema.get("$id"), str):
            schema = _absolutize(schema, schema["$id"])
            _REGISTRY[schema["$id"]] = schema
        loaded.append((path, schema))
    for path, schema in loaded:
        title = schema.get("title") or path.stem
        lines += [f"## {title}", "", f"Schema: `{shown_as}{path.name}`", ""]
        if schema.get("description"):
            lines += [_cell(schema["description"]), ""]
        table = rows(schema)
        if table:
            lines += ["| path | type | required | description |", "|---|---|---|---|"]
            for key, kind, required, text in table:
                lines.append(f"| `{_cell(key)}` | {_cell(kind)} | {'yes' if required else 'no'} "
                             f"| {_cell(text)} |")
        else:
            lines.append(f"Type: {_cell(_type(schema, schema))}.")
        lines.append("")
    return "\n".join(lines)
