"""Exact worst-case detection time under a DoS model (the zoom-out bound T_1).

worst_case_time is the length of the shortest prefix sigma(0..T-1) after which
the property holds (observability: O_sigma(T) has full column rank;
reconstructability: W_T = {0}), maximized over the admissible DoS patterns
(1 = received, 0 = lost); worst_case_pattern attains it.

DoS models (choose one)::

  --varpi K               at most K consecutive losses (assump:consecutiveDOS);
                          terminates without a horizon, also when not observable
  --window D,W            at most D losses in any W consecutive steps
  --periodic PATTERN      the periodic pattern PATTERN PATTERN ... (e.g. 110)
  --automaton FILE        any finite DoS automaton (JSON or GraphML):
                          exact without a horizon (worst time, or a lasso certificate)
  --duration PI_D,NU_D [--frequency PI_F,NU_F]
                          Phi_d(k) <= PI_D + NU_D k (assump:duration), optionally
                          Phi_f(k) <= PI_F + NU_F k (assump:freq), for every k.
                          Duration only, no --horizon: exact for every nu_d in
                          [0, 1] (a reception-tree search: the worst
                          time, or a certificate prefix.cycle^omega, x0).
                          With --frequency, no --horizon: exact as well (the
                          Karp-Miller pumping search);
                          --horizon H caps the layered exploration as before

Bounded runs (--varpi) explore only patterns whose receptions are essential
(dominance: a prefix with a removable reception is dominated by the prefix without
it) and, for invertible A with (C, A) observable, only the states right after a
reception, modulo a prime, with the worst pattern confirmed over Q (exact; the
argument is on the explanation page "Worst-case times: the exploration and its dominance
argument").

The decision comes first: when it shows that some admissible pattern never
resolves (always for --varpi; for the other models when the decision's periodic
certificate, or a rotation of it, is admissible), the answer is that certificate
at the decision's speed, with no exploration.

--mode reachability | controllability: the worst time of the actuation channel
(S_sigma(k) = R^n, or Im A^k inside it; a lost control packet applies u = 0; the
system needs B) under --varpi, --window, --periodic, --automaton or --duration (invertible A:
the dual (A^-T, B^T) under the same patterns; singular A: a search over the subspace reached
and the DoS model's state, with --frequency for controllability only).

Exit codes: 0 every admissible pattern is resolved; 1 some pattern is not
(cycle, doomed state, or still unresolved at the horizon); 2 bad input;
3 budget (--max-states, --timeout) exhausted, with partial statistics.

When a limit runs out under --varpi, the answer is still a certified lower bound:
before exploring, the patterns 0^a 1 (0^j 1)^omega (a, j <= K) are followed to their
first resolution, exactly, and exit 3 says "worst-case time at least T (witnessed by
(001)^86), the exact value not determined within the limit"; the --json document
adds lower_bound (T) and lower_bound_pattern (the first T bits of that pattern: one
bit shorter, it is still unresolved).
--timeout SECONDS (default 60) covers all the work: reading the system, building
the DoS automaton (--periodic, --window: checked inside the construction) and
the exploration.  --graph FILE is checked before any work, written atomically.
--progress: states, depth and rate on stderr.

JSON keys: system, n, mode, model, worst_case_time, worst_case_pattern,
resolved, unresolved_pattern, unresolved_reason, cycle_length, horizon, states,
depth, method, seconds (and eta, consecutive, paper_bound for --duration; without
--horizon also nu_d_threshold and certificate: null or {prefix, cycle, x0}; certificate
also when the decision answered first).  Exit 3 with --json: error,
budget_exhausted, stage, states, depth, seconds, and under --varpi lower_bound,
lower_bound_pattern.
"""

from __future__ import annotations


from verify.runtime.budget import checkpoint, remaining, stage_listener, time_limit
from dosbench.cli.commands._common import (DEFAULT_TIMEOUT, add_budget_arguments, add_json_argument,
                                     add_system_argument, format_integer, parse_budgets,
                                     parse_nonnegative_int, print_json)
from verify.runtime.errors import BudgetExhausted, InputError
from verify.runtime.io import check_output_path, write_atomic
from dosbench.cli.commands._params import add_at_argument, load_system_arg
from verify.observability.primitives import ACTUATION_MODES, MODES
from verify.runtime.progress import ProgressBar, progress_enabled

__all__ = ["add_arguments", "run", "graph_to_dot", "graph_text", "write_graph", "lower_bound_text"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    add_at_argument(parser)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--varpi", metavar="K", help="at most K consecutive losses")
    group.add_argument("--window", metavar="D,W", help="at most D losses in any W consecutive steps")
    group.add_argument("--periodic", metavar="PATTERN", help="one periodic 0/1 pattern")
    group.add_argument("--duration", metavar="PI_D,NU_D", help="averaged duration bound (exact numbers)")
    group.add_argument("--automaton", metavar="FILE",
                       help="a finite DoS automaton file (JSON or GraphML)")
    parser.add_argument("--frequency", metavar="PI_F,NU_F", help="averaged frequency bound (with --duration)")
    parser.add_argument("--mode", choices=MODES, default="observability",
                        help="property to reach (default: observability); reachability or "
                             "controllability: the worst time of the actuation channel (needs B)")
    parser.add_argument("--horizon", metavar="H", help="explore at most H steps")
    add_budget_arguments(parser, default_timeout=DEFAULT_TIMEOUT)
    parser.add_argument("--graph", metavar="FILE",
                        help="write the explored state graph (.graphml, or .dot for Graphviz)")
    add_json_argument(parser)


def _dot_quote(text: object) -> str:
    return '"' + str(text).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def graph_to_dot(G) -> str:
    """The explored state graph as Graphviz DOT text (written by hand, no pydot).

    >>> import networkx as nx
    >>> G = nx.DiGraph(); G.add_node(0, dim=1, state="0"); G.add_edge(0, "resolved", sigma=1)
    >>> print(graph_to_dot(G))
    digraph dosbench {
      "0" [label="0\\ndim=1\\nq=0"];
      "resolved" [label="resolved", shape=doublecircle];
      "0" -> "resolved" [label="1"];
    }
    """
    lines = ["digraph dosbench {"]
    for u, data in G.nodes(data=True):
        if u == "resolved":
            lines.append(f'  {_dot_quote(u)} [label="resolved", shape=doublecircle];')
        else:
            label = f"{u}\ndim={data.get('dim', '')}\nq={data.get('state', '')}"
            extra = ", color=red" if data.get("doomed") else ""
            lines.append(f"  {_dot_quote(u)} [label={_dot_quote(label)}{extra}];")
    for u, v, bit in G.edges(data="sigma"):
        style = "" if bit else ", style=dashed"
        lines.append(f"  {_dot_quote(u)} -> {_dot_quote(v)} [label={_dot_quote(bit)}{style}];")
    lines.append("}")
    return "\n".join(lines)


def write_graph(G, path: str) -> None:
    """GraphML (networkx, attributes as str/int/bool) or DOT by the file suffix, atomically."""
    write_atomic(path, graph_text(G, path), "--graph file")


def graph_text(G, path: str) -> str:
    """The text of :func:`write_graph`: DOT for ``.dot``/``.gv``, GraphML for ``.graphml``."""
    import networkx as nx

    if path.endswith(".dot") or path.endswith(".gv"):
        return graph_to_dot(G) + "\n"
    if not path.endswith(".graphml"):
        raise InputError(f"argument --graph: expected a .graphml or .dot file name, got {path!r}")
    H = nx.DiGraph()
    H.graph.update({k: str(v) for k, v in G.graph.items()})
    for u, data in G.nodes(data=True):
        H.add_node(str(u), **{k: (v if isinstance(v, (bool, int, float)) else str(v)) for k, v in data.items()})
    for u, v, data in G.edges(data=True):
        H.add_edge(str(u), str(v), **{k: (v2 if isinstance(v2, (bool, int, float)) else str(v2))
                                      for k, v2 in data.items()})
    return "\n".join(nx.generate_graphml(H)) + "\n"


def _model(args):
    """Validate the DoS-model flags; return a function building the model (None: averaged)."""
    from verify.dos.models import bounded_runs, parse_pattern, periodic, sliding_window
    from verify.dos.parameters import check_window, read_varpi

    if args.frequency is not None and args.duration is None:
        raise InputError("argument --frequency needs --duration")
    if args.automaton is not None:
        if args.horizon is not None or args.graph is not None:
            raise InputError("argument --automaton: --horizon and --graph are not used (the search "
                             "terminates on its own)")
        return "automaton"
    if args.varpi is not None:
        varpi = read_varpi(args.varpi, "argument --varpi")
        return lambda: bounded_runs(varpi)
    if args.window is not None:
        parts = args.window.split(",")
        if len(parts) != 2:
            raise InputError(f"argument --window expects two integers 'D,W', got {args.window!r}")
        d, w = check_window(parts[0], parts[1], "argument --window")
        return lambda: sliding_window(d, w)
    if args.periodic is not None:
        word = parse_pattern(args.periodic, "the --periodic pattern")
        if not word:
            raise InputError("argument --periodic: the pattern must not be empty")
        return lambda: periodic(word)
    return None


def run(args) -> int:
    from verify.worsttime.documents import duration_worst_time_query, worst_time_document
    from verify.worsttime.explore import averaged_worst_case_time, worst_case_time

    build = _model(args)
    horizon = None if args.horizon is None else parse_nonnegative_int(args.horizon, "argument --horizon")
    max_states, timeout = parse_budgets(args)
    if args.mode in ACTUATION_MODES:
        from dosbench.cli.commands._actuation import run_worst_time_actuation

        return run_worst_time_actuation(args, None if build == "automaton" else build,
                                        max_states, timeout)
    duration = frequency = None
    if build == "automaton":
        return _run_automaton(args, max_states, timeout)
    if build is None:
        from verify.dos.parameters import read_bound

        # checked before the system is read
        duration = read_bound("duration", args.duration, "argument --duration", text=True)
        frequency = read_bound("frequency", args.frequency, "argument --frequency", text=True)
    if args.graph is not None:
        if not args.graph.endswith((".graphml", ".dot", ".gv")):
            raise InputError(f"argument --graph: expected a .graphml or .dot file name, got {args.graph!r}")
        check_output_path(args.graph, "--graph file")
    bar = ProgressBar("dosbench worst-time", progress_enabled(args.progress))
    bar.update(0, stage="reading the system", depth=0, states=0)
    consecutive = exact = None
    stats: dict = {"stage": "reading the system"}
    try:
        with stage_listener(bar.stage if bar.enabled else None), \
                time_limit(timeout, what="worst-time", stats=lambda: dict(stats)):
            system = load_system_arg(args)
            stats.update(stage="building the DoS model", n=system.n)
            model = None if build is None else build()
            stats["stage"] = "exploration"
            checkpoint()
            left = remaining()        # the explorer keeps its own clock: give it what is left
            left = None if left is None else max(left, 1e-3)
            try:
                if model is None and horizon is None:
                    result, consecutive, exact = duration_worst_time_query(
                        system.A, system.C, duration, frequency, args.mode, max_states, left, bar,
                        args.graph is not None)
                elif model is None:
                    result, consecutive = averaged_worst_case_time(
                        system.A, system.C, duration, frequency, mode=args.mode, horizon=horizon,
                        max_states=max_states, timeout=left, progress=bar,
                        keep_graph=args.graph is not None)
                else:
                    result = worst_case_time(system.A, system.C, model, mode=args.mode,
                                             horizon=horizon, max_states=max_states, timeout=left,
                                             progress=bar, keep_graph=args.graph is not None)
            except BudgetExhausted as exc:
                over = remaining()
                if over is None or over > 0:        # the state budget, not the time limit
                    if "lower_bound" not in exc.stats:
                        raise
                    raise BudgetExhausted(str(exc) + lower_bound_text(exc.stats), exc.stats) from None
                # the explorer's clock ran out with the command's: one message for one limit
                raise BudgetExhausted(f"time limit of {timeout:g} s exhausted (worst-time)"
                                      + lower_bound_text(exc.stats), {**stats, **exc.stats}) from None
            if args.graph is not None:
                stats["stage"] = "writing the graph"
                text = graph_text(result.graph, args.graph)
    finally:
        bar.close()
    if args.graph is not None:
        write_atomic(args.graph, text, "--graph file")
    data = worst_time_document(system, result, dos_bounds=build is None, consecutive=consecutive,
                               extra=exact)
    if args.json:
        print_json(data)
    else:
        _print_text(data, result)
        if exact is not None and exact.get("certificate") is not None:
            c = exact["certificate"]
            print(f"  certificate: x0 = [{', '.join(c['x0'])}] has zero received outputs forever")
    return 0 if result.resolved else 1


def lower_bound_text(stats: dict) -> str:
    """What the exit-3 message adds when the certified lower bound is known ("" otherwise)."""
    if "lower_bound" not in stats:
        return ""
    from verify.decision.periodic_bound import power_text

    return (f"; worst-case time at least {stats['lower_bound']} (witnessed by "
            f"{power_text(stats['lower_bound_pattern'])}), the exact value not determined within "
            "the limit")


def _run_automaton(args, max_states, timeout) -> int:
    """``worst-time --automaton FILE`` (dosbench.cli.commands._automaton)."""
    from dosbench.cli.commands._automaton import worst_time_automaton
    from verify.worsttime.documents import worst_time_document

    stats: dict = {"stage": "reading the system"}
    with time_limit(timeout, what="worst-time", stats=lambda: dict(stats)):
        system = load_system_arg(args)
        stats.update(stage="automaton search", n=system.n)
        result, extra = worst_time_automaton(system, args.automaton, args.mode, max_states, None)
    data = worst_time_document(system, result, extra=extra)
    if args.json:
        print_json(data)
    else:
        _print_text(data, result)
        if extra["certificate"] is not None:
            print(f"  certificate: x0 = [{', '.join(extra['certificate']['x0'])}] has zero received "
                  "outputs forever")
    return 0 if result.resolved else 1


def _print_text(data: dict, result) -> None:
    head = f"{data['system']} ({data['mode']}, {data['model']})"
    if result.resolved:
        print(f"{head}: worst-case time {result.worst_case_time}, attained by {result.worst_case_pattern or '(empty)'}")
    elif result.unresolved_reason == "cycle":
        loop = result.unresolved_pattern[-result.cycle_length:]
        print(f"{head}: NOT resolved: {result.unresolved_pattern[:-result.cycle_length]}({loop})^omega "
              "never resolves")
    elif result.unresolved_reason == "doomed":
        print(f"{head}: NOT resolved: after {result.unresolved_pattern or '(empty prefix)'} an unobservable "
              "direction survives every continuation")
    else:
        print(f"{head}: some pattern is unresolved at horizon {result.horizon}: {result.unresolved_pattern}")
    if "consecutive" in data and data["consecutive"] is not None:
        c = data["consecutive"]
        when = (f"by time {c['worst_case_time']} (exact)" if c["resolved"]
                else "never guaranteed (the attacker can avoid them forever)")
        bound = (format_integer(data["paper_bound"]) if data["paper_bound"] is not None
                 else "none (condition fails or n/a)")
        print(f"  eta = {data['eta']}: eta consecutive data {when}; paper bound {bound}")
    print(f"  states {result.states}, depth {result.depth}, {result.seconds:.3f} s")
