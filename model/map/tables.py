"""The table files of a map: ``map.csv`` (always) and ``map.parquet`` (with pyarrow).

Layer: :mod:`model.map`.  One row per grid point, scheme and attacker
(:data:`model.map.conservatism.TABLE_COLUMNS`: name and kind of every column); an empty
cell is a missing value, floats are written by their shortest repr.

Examples
--------
>>> print(csv_text([{"N": 31, "ok": True, "x": None}], (("N", "int"), ("ok", "bool"), ("x", "float"))), end="")
N,ok,x
31,true,
"""

from __future__ import annotations

__all__ = ["csv_text", "parquet_bytes"]


def csv_text(rows: list[dict], columns) -> str:
    """The table as CSV text: a header of the column names, one line per row."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c for c, _ in columns])
    for r in rows:
        out = []
        for c, kind in columns:
            v = r[c]
            if v is None:
                out.append("")
            elif kind == "bool":
                out.append("true" if v else "false")
            elif kind == "float":
                out.append(repr(float(v)))
            else:
                out.append(str(v))
        w.writerow(out)
    return buf.getvalue()


def parquet_bytes(rows: list[dict], columns) -> bytes | None:
    """The table as Parquet bytes, or None when pyarrow is not installed."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return None
    import io

    types = {"str": pa.string(), "int": pa.int64(), "float": pa.float64(), "bool": pa.bool_()}
    table = pa.table({c: pa.array([r[c] for r in rows], type=types[k]) for c, k in columns})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()
