"""Conservatism map: sufficient nu_d bounds vs what the closed loop survives vs the data-rate limit.

Over a grid of quantization levels N (--N) and DoS frequency bounds nu_f (--nu-f),
for every scheme (--schemes) and attacker (--attackers): the paper's sufficient
bound nu_d < intercept + slope nu_f (as `dosbench thresholds` computes it), the
zoom-out conditions, a designed coder's bound at every N (--designed FILE, from
`dosbench design`), the data-rate limit 1 - sum log2|lambda_u| / (p log2 N), and the
empirical threshold: the largest nu_d at which all K trajectories (--trajectories)
converge under the attacker, bracketed by a bisection on the vectorized batch
simulator.  The science is in model.map.conservatism (see its docstring for the verdict
and why a failure below the bound is a counterexample), the figures in
model.map.plots.

Grid specs: START:STOP:STEP (inclusive, exact numbers: 11:201:10, 0:0.1:0.01), a
comma list (51,71,91), or one value; nu_f also takes 'none' (no frequency bound).
With zoom-out (default) every N must be odd (assump:odd).

Execution: every grid point is one task.  Without --workers/--scheduler the tasks
run in this process (no Dask needed); --workers W starts a dask.distributed
LocalCluster of W processes (default: one per core), --scheduler tcp://HOST:PORT
uses a running cluster.  The results are identical whatever the backend (each
point is seeded from its own parameters).  Dask is the optional extra
`pip install -e '.[scale]'`.

Outputs in --out DIR (default ./dosbench-map): map.csv (always) and map.parquet
(when pyarrow is installed), one row per point, scheme and attacker; map.json
(summary); map_nu_d.png (nu_d vs N per scheme) and map_gap.png (heat map of
empirical minus sufficient over N and nu_f); points/ holds one file per computed
entry, keyed by its full parameters: a rerun with the same --out computes only what
is missing (a changed grid or setting never reuses a stale entry).

Exit codes: 0 = map written and no run contradicts a sufficient bound, 1 = some run
does (listed: a counterexample to the theorem or to the implementation), 2 = bad
input (nothing written), 3 = --timeout ran out (finished points are kept; rerun to
resume).
"""

from __future__ import annotations

import json
import os
import re
import time
from fractions import Fraction
from pathlib import Path

from verify.cli.commands._common import (_shown, add_json_argument, add_system_argument,
                                     parse_nonnegative_int, parse_positive_int, parse_real_arg, parse_timeout,
                                     print_json)
from verify.runtime.errors import InputError, ParseError
from verify.exact.numbers import format_rational, parse_rational

__all__ = ["add_arguments", "run", "parse_grid", "parse_scheduler_address", "max_local_workers", "QUICK", "DEFAULTS",
           "FIGURES", "MAX_POINTS"]

#: Defaults of the grid and the search (README).
DEFAULTS = {"N": "11:201:10", "nu_f": "0:0.1:0.01", "schemes": "estimate-general,estimate-contractive",
            "attackers": "rule18", "trajectories": 16, "steps": 1000, "iterations": 9, "split": 7}
#: --quick: a small grid (about 30 s on 2 cores in-process); explicit options still win.
QUICK = {"N": "31:111:20", "nu_f": "0:0.1:0.025", "trajectories": 8, "steps": 600, "iterations": 7}
FIGURES = ("map_nu_d.png", "map_gap.png")
#: Largest number of grid points accepted.
MAX_POINTS = 100_000
_MAX_AXIS = 10_000
_CONNECT_TIMEOUT = 10.0
_ADDRESS = re.compile(r"tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]*[A-Za-z0-9])?):([0-9]{1,5})")


def add_arguments(parser) -> None:
    from model.control.batch_attackers import BATCH_ATTACKERS
    from model.map.conservatism import SPLITS, VERDICTS

    add_system_argument(parser)
    parser.add_argument("--schemes", metavar="S1,S2,...", default=None,
                        help=f"encoding schemes (default {DEFAULTS['schemes']})")
    parser.add_argument("--N", dest="N", metavar="SPEC", default=None,
                        help=f"quantization levels: START:STOP:STEP, a list or a value (default {DEFAULTS['N']})")
    parser.add_argument("--nu-f", dest="nu_f", metavar="SPEC", default=None,
                        help=f"DoS frequency bounds nu_f, as --N, or 'none' (default {DEFAULTS['nu_f']})")
    parser.add_argument("--attackers", metavar="A1,A2", default=None,
                        help=f"attackers, of {', '.join(BATCH_ATTACKERS)} (default rule18 = eq:DoS_rule)")
    parser.add_argument("--designed", nargs="+", metavar="FILE", default=(),
                        help="design files of `dosbench design` (or SCHEME=FILE): their bound at every N")
    parser.add_argument("--trajectories", metavar="K", default=None,
                        help=f"initial states per point, all must converge (default {DEFAULTS['trajectories']})")
    parser.add_argument("--steps", metavar="T", default=None,
                        help=f"horizon of every run (default {DEFAULTS['steps']})")
    parser.add_argument("--iterations", metavar="I", default=None,
                        help=f"bisection steps: bracket width 2^-I (default {DEFAULTS['iterations']})")
    parser.add_argument("--split", metavar="M", default=None,
                        help=f"values per bisection round, one of {', '.join(map(str, SPLITS))} "
                             f"(default {DEFAULTS['split']})")
    parser.add_argument("--verdict", choices=VERDICTS, default="endpoint",
                        help="endpoint: E_R(T) < E_R(T1) (default; guaranteed below the bound); "
                             "trend: also a negative log-slope (dosbench simulate's verdict)")
    parser.add_argument("--zoom-out", dest="zoom_out", choices=("consecutive", "none"),
                        default="consecutive",
                        help="combined zoom-out/zoom-in coder (default; N odd) or zoom-in only")
    parser.add_argument("--Pi-d", dest="Pi_d", metavar="PI_D", default="2",
                        help="Pi_d of the attacker's duration bound (default 2, Section V)")
    parser.add_argument("--Pi-f", dest="Pi_f", metavar="PI_F", default="1",
                        help="Pi_f of the attacker's frequency bound (default 1, Section V)")
    parser.add_argument("--horizon", metavar="H", default="8",
                        help="look-ahead attacker's horizon (default 8)")
    parser.add_argument("--seed", metavar="S", default="0", help="base seed of the initial states")
    backend = parser.add_mutually_exclusive_group()
    backend.add_argument("--workers", metavar="W", nargs="?", const="cores", default=None,
                         help="run on a dask LocalCluster of W processes (default W = cores; at most 4 per core, at least 8)")
    backend.add_argument("--scheduler", metavar="ADDRESS", default=None,
                         help="run on a running dask cluster, tcp://HOST:PORT (connect and handshake "
                              f"within min(--timeout, {_CONNECT_TIMEOUT:g} s), else exit 2)")
    parser.add_argument("--out", default="dosbench-map", metavar="DIR",
                        help="output directory (created; default ./dosbench-map); reruns resume")
    parser.add_argument("--quick", action="store_true",
                        help=f"small grid (--N {QUICK['N']} --nu-f {QUICK['nu_f']}, K = "
                             f"{QUICK['trajectories']}, {QUICK['steps']} steps)")
    parser.add_argument("--progress", action="store_true",
                        help="show a progress line on stderr (default: only when stderr is a terminal)")
    parser.add_argument("--timeout", metavar="SECONDS", default=None,
                        help="stop with exit 3 after SECONDS (finished points are kept)")
    add_json_argument(parser)


# -- argument parsing ---------------------------------------------------------------------

def parse_grid(text: str, name: str, *, integer: bool, allow_none: bool = False) -> list:
    """A grid axis: ``START:STOP:STEP`` (inclusive), a comma list or one value; exact.

    Values come out sorted; ``none`` (with ``allow_none``) is None and sorts first.

    Examples
    --------
    >>> parse_grid("11:31:10", "--N", integer=True)
    [11, 21, 31]
    >>> [str(v) for v in parse_grid("0:0.1:0.05", "--nu-f", integer=False)]
    ['0', '1/20', '1/10']
    >>> parse_grid("11:5:1", "--N", integer=True)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --N: 11:5:1 is empty (STOP 5 < START 11)
    >>> parse_grid("a:b", "--N", integer=True)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --N: expected START:STOP:STEP, a comma-separated list or one value, got 'a:b'
    """
    text = str(text).strip()
    where = f"argument {name}"
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise InputError(f"{where}: expected START:STOP:STEP, a comma-separated list or one "
                             f"value, got {text!r}")
        start, stop, step = (_number(p, where, integer) for p in parts)
        if step <= 0:
            raise InputError(f"{where}: STEP must be positive, got {format_rational(step)} in {text}")
        if stop < start:
            raise InputError(f"{where}: {text} is empty (STOP {format_rational(stop)} < START "
                             f"{format_rational(start)})")
        count = int((stop - start) // step) + 1
        if count > _MAX_AXIS:
            raise InputError(f"{where}: {text} has {count} values (at most {_MAX_AXIS})")
        values = [start + i * step for i in range(count)]
    else:
        parts = [p.strip() for p in text.split(",")]
        if not text or any(p == "" for p in parts):
            raise InputError(f"{where}: expected START:STOP:STEP, a comma-separated list or one "
                             f"value, got {text!r}")
        if len(parts) > _MAX_AXIS:
            raise InputError(f"{where}: {len(parts)} values (at most {_MAX_AXIS})")
        values = [None if allow_none and p.lower() == "none" else _number(p, where, integer)
                  for p in parts]
    if len(set(values)) != len(values):
        raise InputError(f"{where}: {text} repeats a value")
    values.sort(key=lambda v: (v is not None, v if v is not None else 0))
    return [int(v) for v in values] if integer else values


#: Largest quantization level of a grid (as ``dosbench design --N``).
_MAX_LEVEL = 10**12


def _number(text: str, where: str, integer: bool) -> Fraction:
    try:
        v = parse_rational(text.strip(), where)
    except (ParseError, InputError):
        raise InputError(f"{where}: expected START:STOP:STEP, a comma-separated list or one value, "
                         f"got {text.strip()!r} where a number belongs") from None
    if integer and v.denominator != 1:
        raise InputError(f"{where}: {_shown(text.strip())} is not an integer")
    if integer and abs(v) > _MAX_LEVEL:
        raise InputError(f"{where}: {_shown(text.strip())} is absurdly large (at most 10^12)")
    return v


def parse_scheduler_address(text: str) -> str:
    """``tcp://HOST:PORT`` with a port in 1..65535 (checked before any connection).

    >>> parse_scheduler_address("tcp://127.0.0.1:8786")
    'tcp://127.0.0.1:8786'
    >>> parse_scheduler_address("127.0.0.1:8786")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --scheduler: expected tcp://HOST:PORT, got '127.0.0.1:8786'
    """
    m = _ADDRESS.fullmatch(str(text).strip())
    if not m or not 1 <= int(m.group(2)) <= 65535:
        raise InputError(f"argument --scheduler: expected tcp://HOST:PORT, got {text!r}")
    return str(text).strip()


def _list(text: str, name: str, choices) -> list[str]:
    items = [p.strip() for p in str(text).split(",")]
    if not items or any(not p for p in items):
        raise InputError(f"argument {name}: expected a comma-separated list, got {text!r}")
    for p in items:
        if p not in choices:
            raise InputError(f"argument {name}: unknown {p!r} (choose from {', '.join(choices)})")
    if len(set(items)) != len(items):
        raise InputError(f"argument {name}: {text} repeats a value")
    return items


def _designed_args(values) -> list[tuple[str | None, str]]:
    from model.control.conditions import SCHEMES

    out = []
    for v in values:
        scheme, sep, path = str(v).partition("=")
        if sep and scheme in SCHEMES:
            out.append((scheme, path))
        else:
            out.append((None, str(v)))
    return out


def _settings(args):
    from model.map.conservatism import MapSettings

    quick = args.quick

    def pick(name: str):
        given = getattr(args, name)
        if given is not None:
            return given
        return QUICK.get(name, DEFAULTS.get(name)) if quick else DEFAULTS.get(name)

    settings = MapSettings(
        trajectories=parse_positive_int(pick("trajectories"), "argument --trajectories", maximum=10**5),
        steps=parse_positive_int(pick("steps"), "argument --steps", maximum=10**7),
        iterations=parse_nonnegative_int(pick("iterations"), "argument --iterations", maximum=40),
        split=parse_positive_int(pick("split"), "argument --split", maximum=15),
        Pi_d=parse_real_arg(args.Pi_d, "argument --Pi-d"), Pi_f=parse_real_arg(args.Pi_f, "argument --Pi-f"),
        seed=parse_nonnegative_int(args.seed, "argument --seed", maximum=2**63 - 1),
        horizon=parse_positive_int(args.horizon, "argument --horizon", maximum=12),
        zoom_out=args.zoom_out == "consecutive", verdict=args.verdict)
    return settings, pick


# -- results on disk ------------------------------------------------------------------------

def _entry_path(folder: Path, key: dict) -> Path:
    import hashlib

    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode("utf-8")).hexdigest()[:24]
    return folder / "points" / f"{digest}.json"


def _load_entry(path: Path, key: dict):
    """The stored result for ``key``, or None (missing, unreadable, or another key)."""
    from model.map.conservatism import MAP_FORMAT, EmpiricalThreshold
    from verify.runtime.io import parse_json, read_text_file

    if not path.is_file():
        return None, False
    try:
        doc = parse_json(read_text_file(path, "stored map entry"), str(path))
        if doc.get("format") != MAP_FORMAT or doc.get("key") != json.loads(json.dumps(key)):
            return None, True
        return EmpiricalThreshold.from_json(doc["result"]), False
    except Exception:       # a damaged or foreign file is recomputed, never trusted
        return None, True


def _store_entry(path: Path, key: dict, entry: dict) -> None:
    from model.map.conservatism import MAP_FORMAT
    from verify.runtime.io import write_atomic

    doc = {"format": MAP_FORMAT, "key": key, "result": entry["result"], "seconds": entry["seconds"]}
    write_atomic(path, json.dumps(doc, indent=1, sort_keys=True) + "\n")


# -- backends ---------------------------------------------------------------------------------

def _need_dask():
    try:
        import distributed
    except ImportError:
        raise InputError("--workers and --scheduler need dask[distributed]: install the extra "
                         "with pip install -e '.[scale]' (or pip install 'dask[distributed]')") from None
    return distributed


def _connect_scheduler(distributed, address: str, limit: float):
    """``(client, address, workers)`` of the scheduler at ``address``, connected *and* talked to
    within ``limit`` seconds, or InputError (one line).

    The connection, Dask's handshake and the first request (``scheduler_info``) run in a
    daemon thread that this one waits for at most ``limit`` seconds: a peer that accepts the
    TCP connection and never answers would otherwise block the handshake for good (Dask's
    own ``timeout`` covers the connection only), and a peer that is not a Dask scheduler
    makes the client fail in arbitrary ways (an HTTP server's first bytes read as a frame
    length of exabytes: ``MemoryError``; garbage frames: ``struct.error``, ``TypeError``,
    ...).  Every such failure is "not a scheduler": exit 2.  A connection that completes
    after the limit is closed by the thread itself.
    """
    import threading

    state: dict = {}
    lock = threading.Lock()

    def attempt():
        client = None
        try:
            client = distributed.Client(address, timeout=f"{limit}s")
            info = client.scheduler_info()
            result = (client, client.scheduler.address, len(info.get("workers", {})))
        except BaseException as exc:          # noqa: BLE001 - any failure means "no scheduler"
            if client is not None:
                _close_quietly(client)
            with lock:
                state["error"] = exc
            return
        with lock:
            if state.get("abandoned"):
                _close_quietly(client)
            else:
                state["result"] = result

    thread = threading.Thread(target=attempt, name="dosbench-scheduler-connect", daemon=True)
    thread.start()
    thread.join(limit)
    with lock:
        if "result" in state:
            return state["result"]
        exc = state.get("error")
        if exc is None:
            state["abandoned"] = True
    if exc is None:
        raise InputError(f"cannot connect to scheduler {address} (no Dask handshake within "
                         f"{limit:g} s: not a Dask scheduler, or not answering)")
    text = str(exc).splitlines()[0].strip() if str(exc).strip() else "no answer"
    if len(text) > 120:
        text = text[:117] + "..."
    kind = "connection" if isinstance(exc, (OSError, TimeoutError)) else "not a Dask scheduler"
    raise InputError(f"cannot connect to scheduler {address} ({kind}: {type(exc).__name__}: {text})")


def _close_quietly(client) -> None:
    try:
        client.close(timeout=2)
    except Exception:   # pragma: no cover - the connection is broken anyway
        pass


class _Dask:
    """A dask.distributed client on a LocalCluster we start or a scheduler we connect to."""

    def __init__(self, *, workers: int | None = None, address: str | None = None,
                 connect_timeout: float = _CONNECT_TIMEOUT):
        import logging

        distributed = _need_dask()
        for name in ("distributed", "tornado", "asyncio"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
        self.cluster = None
        self.kind = "scheduler" if address else "local-cluster"
        if address:
            self.client, self.address, self.workers = _connect_scheduler(distributed, address,
                                                                         connect_timeout)
            return
        try:
            self.cluster = distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True,
                dashboard_address=None, silence_logs=logging.CRITICAL)
            self.client = distributed.Client(self.cluster, timeout=f"{connect_timeout}s")
        except (OSError, TimeoutError, ValueError) as exc:
            self.close()
            what = f"a LocalCluster of {workers} workers"
            raise InputError(f"cannot connect to {what} ({type(exc).__name__}: "
                             f"{str(exc).splitlines()[0] if str(exc) else 'no answer'})") from None
        self.address = self.client.scheduler.address
        self.workers = len(self.client.scheduler_info().get("workers", {}))

    def run(self, tasks, timeout: float | None):
        """Yield ``(index, result)`` as tasks finish; raise TimeoutError after ``timeout`` s."""
        import distributed

        from model.map.conservatism import compute_point

        futures = {self.client.submit(compute_point, t, pure=False): i for i, t in enumerate(tasks)}
        try:
            for fut, result in distributed.as_completed(futures, with_results=True, timeout=timeout):
                yield futures[fut], result
        finally:
            for fut in futures:
                fut.cancel()

    def close(self) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            try:
                client.close()
            except Exception:   # pragma: no cover - shutting down anyway
                pass
        if self.cluster is not None:
            try:
                self.cluster.close()
            except Exception:   # pragma: no cover
                pass


def _in_process(tasks):
    from model.map.conservatism import compute_point
    from verify.runtime.budget import checkpoint

    for i, t in enumerate(tasks):
        yield i, compute_point(t, checkpoint=checkpoint)


# -- the table files --------------------------------------------------------------------------

def _csv_text(rows: list[dict], columns) -> str:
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


def _parquet_bytes(rows: list[dict], columns) -> bytes | None:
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


# -- the command -------------------------------------------------------------------------------

def _check_out(out: Path) -> None:
    from verify.runtime.io import check_output_path

    if out.exists():
        if not out.is_dir():
            raise InputError(f"--out {out} exists and is not a directory")
        check_output_path(out / "map.json")
        if (out / "points").exists() and not (out / "points").is_dir():
            raise InputError(f"--out {out}: {out / 'points'} is not a directory")
    else:
        check_output_path(out, "output directory")


def _fmt(v, digits: int = 4) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def max_local_workers() -> int:
    """Most processes ``--workers`` may start here: 4 per core, at least 8.

    Each worker is a Python process of about 100 MB that imports numpy and the model; a
    thousand of them on a small machine is not a map but a hang (measured: 1,000 on 2
    cores did not start within a minute).  A larger cluster is a ``--scheduler``.
    """
    return max(8, 4 * (os.cpu_count() or 1))


def run(args) -> int:
    from verify.runtime.budget import remaining, time_limit
    from verify.runtime.progress import ProgressBar, progress_enabled

    t_all = time.perf_counter()
    from model.control.batch_attackers import BATCH_ATTACKERS
    from model.control.conditions import SCHEMES

    settings, pick = _settings(args)
    schemes = _list(pick("schemes"), "--schemes", SCHEMES)
    attackers = _list(pick("attackers"), "--attackers", BATCH_ATTACKERS)
    N_values = parse_grid(pick("N"), "--N", integer=True)
    nu_f_values = parse_grid(pick("nu_f"), "--nu-f", integer=False, allow_none=True)
    from model.control.floats import to_float

    for v in nu_f_values:               # the map computes with float(nu_f): 1e-400 would be 0
        if v is not None:
            to_float(v, "argument --nu-f")
    if len(N_values) * len(nu_f_values) > MAX_POINTS:
        raise InputError(f"the grid has {len(N_values) * len(nu_f_values)} points (at most {MAX_POINTS})")
    workers = None
    if args.workers is not None:
        workers = ((os.cpu_count() or 1) if args.workers == "cores" else
                   parse_positive_int(args.workers, "argument --workers", maximum=max_local_workers()))
    address = None if args.scheduler is None else parse_scheduler_address(args.scheduler)
    timeout = parse_timeout(args.timeout)
    designed_args = _designed_args(args.designed)
    out = Path(args.out)
    _check_out(out)

    from model.map.conservatism import MAP_FORMAT, TABLE_COLUMNS, assemble, designed_coder, plan_map
    from model.design.coder import load_design_file
    from model.control.plant import design_gains
    from verify.systems.files import load_system

    system = load_system(args.system)
    gains = design_gains(system)
    designed = []
    for scheme, path in designed_args:
        f = load_design_file(path)
        designed.append(designed_coder(f, system, gains, scheme))
    plan = plan_map(system, gains, schemes=schemes, attackers=attackers, N_values=N_values,
                    nu_f_values=nu_f_values, settings=settings, designed=designed)
    timing = {"setup": time.perf_counter() - t_all}

    # what is stored already
    results: dict = {}
    todo: dict = {}
    keys: dict = {}
    stale = 0
    for N, nf in plan.points:
        for scheme, attacker in plan.entries:
            key = plan.entry_key(N, nf, scheme, attacker)
            keys[(N, nf, scheme, attacker)] = key
            found, bad = _load_entry(_entry_path(out, key), key)
            stale += bad
            if found is None:
                todo.setdefault((N, nf), []).append((scheme, attacker))
            else:
                results[(N, nf, scheme, attacker)] = found
    reused = len(results)
    tasks = [plan.task(N, nf, entries) for (N, nf), entries in todo.items()]

    backend = None
    if tasks and (workers is not None or address is not None):
        backend = _Dask(workers=workers, address=address,
                        connect_timeout=min(_CONNECT_TIMEOUT, timeout or _CONNECT_TIMEOUT))
    kind = backend.kind if backend else "in-process"
    (out / "points").mkdir(parents=True, exist_ok=True)
    bar = ProgressBar("dosbench map", progress_enabled(args.progress), total=len(tasks))
    computed = 0
    cpu = 0.0
    t0 = time.perf_counter()
    stats = lambda: {"points_done": bar.done, "points_total": len(tasks),  # noqa: E731
                     "entries_computed": computed, "entries_reused": reused, "out": str(out)}
    try:
        with time_limit(timeout, what="map (finished points are kept; rerun to resume)", stats=stats):
            stream = backend.run(tasks, remaining()) if backend else _in_process(tasks)
            try:
                for i, entries in stream:
                    t = tasks[i]
                    from model.map.conservatism import EmpiricalThreshold

                    for e in entries:
                        k = (t.N, t.nu_f, e["scheme"], e["attacker"])
                        _store_entry(_entry_path(out, keys[k]), keys[k], e)
                        results[k] = EmpiricalThreshold.from_json(e["result"])
                        computed += 1
                        cpu += e["seconds"]
                    bar.update(1, entries=computed, reused=reused)
            except TimeoutError:
                from verify.runtime.errors import BudgetExhausted

                raise BudgetExhausted(f"time limit of {timeout:g} s exhausted (map; finished points "
                                      f"are kept in {out}; rerun to resume)", stats()) from None
    finally:
        bar.close()
        if backend is not None:
            workers_seen = backend.workers
            backend_address = backend.address
            backend.close()
    timing["empirical"] = time.perf_counter() - t0
    timing["empirical_cpu"] = cpu

    t0 = time.perf_counter()
    rows, summary = assemble(plan, results)
    csv_text = _csv_text(rows, TABLE_COLUMNS)
    parquet = _parquet_bytes(rows, TABLE_COLUMNS)
    from model.map import plots as map_plots

    images = {"map_nu_d.png": map_plots.plot_bounds_vs_N(rows, plan),
              "map_gap.png": map_plots.plot_gap_heatmap(rows, plan)}
    timing["figures"] = time.perf_counter() - t0
    timing["total"] = time.perf_counter() - t_all
    doc = {
        "system": plan.system, "format": MAP_FORMAT,
        "spec_hash": plan.spec_hash,
        "grid": {"N": list(plan.N_values),
                 "nu_f": [None if v is None else format_rational(v) for v in plan.nu_f_values]},
        "schemes": list(plan.schemes), "attackers": list(plan.attackers),
        "settings": plan.settings.to_json(),
        "backend": {"kind": kind, "workers": workers_seen if backend else None,
                    "address": backend_address if backend and kind == "scheduler" else None},
        "table": {"csv": "map.csv", "parquet": "map.parquet" if parquet is not None else None,
                  "parquet_note": ("written with pyarrow" if parquet is not None else
                                   "pyarrow is not installed: CSV only (pip install -e '.[scale]')"),
                  "rows": len(rows), "columns": [c for c, _ in TABLE_COLUMNS]},
        "points": {"total": len(plan.points), "entries": len(plan.points) * len(plan.entries),
                   "computed": computed, "reused": reused, "recomputed_stale": stale},
        "data_rate": {"unstable_bits": plan.unstable_bits, "outputs": system.outputs},
        "designed": [d.to_json() for d in plan.designed.values()],
        "eta": plan.eta,
        "summary": summary["schemes"],
        "violations": summary["violations"],
        "figures": list(images),
        "timing": {k: round(v, 4) for k, v in timing.items()},
        "holds": not summary["violations"],
    }
    from verify.runtime.io import write_atomic

    write_atomic(out / "map.csv", csv_text)
    if parquet is not None:
        write_atomic(out / "map.parquet", parquet)
    for name, png in images.items():
        write_atomic(out / name, png)
    write_atomic(out / "map.json", json.dumps(doc, indent=2) + "\n")
    if args.json:
        print_json(doc)
    else:
        _print_text(doc, rows, plan, out)
    return 0 if doc["holds"] else 1


def _print_text(doc: dict, rows: list[dict], plan, out: Path) -> None:
    s = plan.settings
    nf = [("none" if v is None else format_rational(v)) for v in plan.nu_f_values]
    lines = [f"{plan.system}: map over N = {_axis([str(v) for v in plan.N_values])} x nu_f = "
             f"{_axis(nf)} ({len(plan.points)} points), schemes {', '.join(plan.schemes)}, attackers "
             f"{', '.join(plan.attackers)}; K = {s.trajectories} trajectories, {s.steps} steps, "
             f"verdict {s.verdict}",
             f"  {doc['points']['entries']} entries: {doc['points']['computed']} computed, "
             f"{doc['points']['reused']} reused ({doc['backend']['kind']}"
             + (f", {doc['backend']['workers']} workers" if doc['backend']['workers'] else "")
             + f"), {doc['timing']['total']:.1f} s"]
    if len(rows) <= 40:
        lines.append(f"  {'scheme':22} {'attacker':9} {'N':>5} {'nu_f':>6} {'suff.':>7} {'designed':>8} "
                     f"{'empirical bracket':>19} {'data-rate':>9}")
        for r in rows:
            br = ("-" if r["empirical_lo"] is None and r["empirical_hi"] is None else
                  f"[{_fmt(r['empirical_lo'])}, {_fmt(r['empirical_hi'])}]")
            lines.append(f"  {r['scheme']:22} {r['attacker']:9} {r['N']:5d} {r['nu_f_exact']:>6} "
                         f"{_fmt(r['nu_d_sufficient']):>7} {_fmt(r['nu_d_designed']):>8} {br:>19} "
                         f"{_fmt(r['nu_d_data_rate']):>9}")
    for scheme, sm in doc["summary"].items():
        gap = sm["empirical_minus_sufficient"]
        lines.append(f"  {scheme} ({sm['theorem']}): empirical - sufficient "
                     + ("-" if gap is None else f"min {gap['min']:+.4f} median {gap['median']:+.4f} "
                        f"max {gap['max']:+.4f}")
                     + f"; bound inside the bracket at {sm['bound_inside_bracket']} of "
                       f"{sm['with_bound']}; empirical below the bound at {sm['empirical_below_bound']}; "
                       f"violations {sm['violations']}")
    for v in doc["violations"]:
        lines.append(f"  COUNTEREXAMPLE: {v['scheme']} {v['attacker']} N = {v['N']} nu_f = {v['nu_f']} "
                     f"nu_d = {v['nu_d']}: {v['reason']}")
    files = ["map.csv"] + (["map.parquet"] if doc["table"]["parquet"] else []) + ["map.json"] + doc["figures"]
    lines.append(f"  wrote {', '.join(files)} to {out}")
    print("\n".join(lines))


def _axis(values: list[str]) -> str:
    return values[0] if len(values) == 1 else f"{values[0]}..{values[-1]} ({len(values)} values)"
