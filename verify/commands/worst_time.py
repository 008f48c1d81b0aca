"""Exact worst-case detection time under a DoS model (the zoom-out bound T_1).

worst_case_time is the length of the shortest prefix sigma(0..T-1) after which
the property holds (observability: O_sigma(T) has full column rank;
reconstructability: W_T = {0}), maximized over the admissible DoS patterns
(1 = received, 0 = lost); worst_case_pattern attains it.

DoS models (choose one):
  --varpi K               at most K consecutive losses (assump:consecutiveDOS);
                          terminates without a horizon, also when not observable
  --window D,W            at most D losses in any W consecutive steps
  --periodic PATTERN      the periodic pattern PATTERN PATTERN ... (e.g. 110)
  --duration PI_D,NU_D [--frequency PI_F,NU_F]
                          Phi_d(k) <= PI_D + NU_D k (assump:duration), optionally
                          Phi_f(k) <= PI_F + NU_F k (assump:freq), for every k;
                          --horizon H, or by default the exact time by which eta
                          consecutive data arrive (which bounds it)

Bounded runs (--varpi) explore only patterns whose receptions are essential
(dominance: a prefix with a removable reception is dominated by the prefix without
it) and, for invertible A with (C, A) observable, only the states right after a
reception, modulo a prime, with the worst pattern confirmed over Q (exact; see
verify/explore.py).

Exit codes: 0 every admissible pattern is resolved; 1 some pattern is not
(cycle, doomed state, or still unresolved at the horizon); 2 bad input;
3 budget (--max-states, --timeout: one limit on all the work, reading the system
included) exhausted, with partial statistics.  --progress: states, depth and rate
on stderr.

JSON keys: system, n, mode, model, worst_case_time, worst_case_pattern,
resolved, unresolved_pattern, unresolved_reason, cycle_length, horizon, states,
depth, method, seconds (and eta, consecutive, paper_bound for --duration).
"""

from __future__ import annotations

from verify.budget import time_limit
from verify.commands._common import (add_budget_arguments, add_json_argument, add_system_argument,
                                     parse_budgets, parse_int_list, parse_nonnegative_int,
                                     parse_rational_pair, print_json)
from verify.errors import InputError
from verify.io import write_atomic
from verify.observability import MODES
from verify.progress import ProgressBar, progress_enabled

__all__ = ["add_arguments", "run", "graph_to_dot", "write_graph"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--varpi", metavar="K", help="at most K consecutive losses")
    group.add_argument("--window", metavar="D,W", help="at most D losses in any W consecutive steps")
    group.add_argument("--periodic", metavar="PATTERN", help="one periodic 0/1 pattern")
    group.add_argument("--duration", metavar="PI_D,NU_D", help="averaged duration bound (exact numbers)")
    parser.add_argument("--frequency", metavar="PI_F,NU_F", help="averaged frequency bound (with --duration)")
    parser.add_argument("--mode", choices=MODES, default="observability",
                        help="property to reach (default: observability)")
    parser.add_argument("--horizon", metavar="H", help="explore at most H steps")
    add_budget_arguments(parser)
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
    import networkx as nx

    if path.endswith(".dot") or path.endswith(".gv"):
        write_atomic(path, graph_to_dot(G) + "\n")
        return
    if not path.endswith(".graphml"):
        raise InputError(f"argument --graph: expected a .graphml or .dot file name, got {path!r}")
    H = nx.DiGraph()
    H.graph.update({k: str(v) for k, v in G.graph.items()})
    for u, data in G.nodes(data=True):
        H.add_node(str(u), **{k: (v if isinstance(v, (bool, int, float)) else str(v)) for k, v in data.items()})
    for u, v, data in G.edges(data=True):
        H.add_edge(str(u), str(v), **{k: (v2 if isinstance(v2, (bool, int, float)) else str(v2))
                                      for k, v2 in data.items()})
    write_atomic(path, "\n".join(nx.generate_graphml(H)) + "\n")


def _model(args):
    from verify.dos import bounded_runs, periodic, sliding_window

    if args.frequency is not None and args.duration is None:
        raise InputError("argument --frequency needs --duration")
    if args.varpi is not None:
        return bounded_runs(parse_nonnegative_int(args.varpi, "argument --varpi", maximum=10**4))
    if args.window is not None:
        parts = parse_int_list(args.window, "argument --window")
        if len(parts) != 2:
            raise InputError(f"argument --window expects two integers 'D,W', got {args.window!r}")
        return sliding_window(parts[0], parts[1])
    if args.periodic is not None:
        return periodic(args.periodic)
    return None


def run(args) -> int:
    from verify.explore import averaged_worst_case_time, worst_case_time
    from verify.systems import load_system

    model = _model(args)
    horizon = None if args.horizon is None else parse_nonnegative_int(args.horizon, "argument --horizon")
    max_states, timeout = parse_budgets(args)
    duration = frequency = None
    if model is None:
        duration = parse_rational_pair(args.duration, "argument --duration")
        if args.frequency is not None:
            frequency = parse_rational_pair(args.frequency, "argument --frequency")
        from verify.dos import DosConstraints

        DosConstraints(duration=duration, frequency=frequency)   # validate before loading the system
    if args.graph is not None and not (args.graph.endswith((".graphml", ".dot", ".gv"))):
        raise InputError(f"argument --graph: expected a .graphml or .dot file name, got {args.graph!r}")
    bar = ProgressBar("dosbench worst-time", progress_enabled(args.progress))
    stage = {"stage": "reading the system"}
    consecutive = None
    try:
        with time_limit(timeout, what="worst-time", stats=lambda: dict(stage)):
            system = load_system(args.system)
            stage["stage"] = "exploration"
            if model is None:
                result, consecutive = averaged_worst_case_time(
                    system.A, system.C, duration, frequency, mode=args.mode, horizon=horizon,
                    max_states=max_states, timeout=timeout, progress=bar,
                    keep_graph=args.graph is not None)
            else:
                result = worst_case_time(system.A, system.C, model, mode=args.mode, horizon=horizon,
                                         max_states=max_states, timeout=timeout, progress=bar,
                                         keep_graph=args.graph is not None)
    finally:
        bar.close()
    if args.graph is not None:
        write_graph(result.graph, args.graph)
    data = {"system": system.name, "n": system.n, **result.to_dict()}
    if model is None:
        invertible = system.A.det() != 0
        applies = args.mode == "reconstructability" or invertible
        data["eta"] = None if consecutive is None else consecutive.eta
        data["consecutive"] = None if consecutive is None else consecutive.to_dict()
        data["paper_bound"] = consecutive.paper_bound if (consecutive is not None and applies) else None
    if args.json:
        print_json(data)
    else:
        _print_text(data, result)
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
        bound = data["paper_bound"] if data["paper_bound"] is not None else "none (condition fails or n/a)"
        print(f"  eta = {data['eta']}: eta consecutive data {when}; paper bound {bound}")
    print(f"  states {result.states}, depth {result.depth}, {result.seconds:.3f} s")
