"""The JSON documents' reference: every ``*.json`` JSON Schema of a directory as a table.

Pure Python (no Sphinx). :func:`render` gives the MyST text of
``docs/reference/json-documents.md``: one section per schema (its ``title`` and
``description``) with a table of keys: path, type, required, description. Paths are dotted;
``[]`` is an array's items, ``*`` the values of an object's ``additionalProperties``;
``$ref`` to ``#/$defs/...`` (or ``definitions``) is followed, once per path.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["rows", "render"]


def _resolve(schema: dict, root: dict) -> dict:
    seen = set()
    while isinstance(schema, dict) and "$ref" in schema and schema["$ref"].startswith("#/"):
        ref = schema["$ref"]
        if ref in seen:
            break
        seen.add(ref)
        target = root
        for part in ref[2:].split("/"):
            target = target.get(part, {}) if isinstance(target, dict) else {}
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
    for path in files:
        schema = json.loads(path.read_text(encoding="utf-8"))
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
