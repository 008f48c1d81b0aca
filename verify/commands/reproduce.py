"""Rerun the paper's numerical example (Section V) on the embedded batch reactor.

Prints the table  quantity | paper | ours | relative difference  for every
number Section V prints (theta_a, vartheta_a, the N -> infinity limits, the
bounds at N = 71, the nu_f bounds, the zooming-out conditions), writes the
figures fig:Nnud, fig:Nnudf (3-D surface and contour), fig:Nnud_origin and the
four time responses fig:stable, fig:unstable, fig:stable_freq,
fig:unstable_freq as PNG, a self-contained report.html (table and figures
embedded) and report.json.  It also searches (bisection) the DoS duration
(coro:simle_case, N = 71) and frequency (thm:state_conv, nu_d = 0.15) at which
the closed loop under the rule eq:DoS_rule, and under the look-ahead attacker,
stops converging, and reports the decision-procedure facts of the plant
(max_varpi, worst time for varpi = 1..3).

The science is in model.section_v (numbers, statements, runs, bisection through
model.tightness), the figures in model.plotting, the report in model.report;
this command handles the arguments, the stages and the files.

Setup (DESIGN.md, "Facts measured for Section V"): A_c[4,3] = +1.343 (the
paper's -1.343 is a typo), ZOH h = 0.2, K = dlqr(A, B, I, I), L the
predictor-form Kalman gain (noise I, 0.1 I), R = V^-1 with unit-2-norm
eigenvector columns of A - LC (coro:simle_case), A (thm:state_conv), A_cl
(coro:simle_case_origin), rho = varrho(A - LC), M0 and M the sups of
eq:normcond_all.

A row is ok when |ours - paper| <= 2 % of |paper|; a row that is not is shown
as a MISMATCH with its reason.  Exit codes: 0 = every row within 2 %, 1 = some
row is not, 2 = bad input (e.g. --out is a file, a file is a parent of it, or
it is under /proc: checked before any work, and nothing is written), 3 = the
--timeout (default 600 s, over all the work) ran out: nothing is written and,
with --json, the partial statistics (stage, timing) are printed.

Beyond the paper (issue 15): the designed R (model.design) for coro:simle_case
(free R and free R,L) and thm:state_conv (nu_f = 0) at N = 71, their
certified bounds beside the paper's, the data-rate limit, the zoom-out cap,
fig_Nnud_designed.png (fig:Nnud with the designed coders' curves), the design
files design_coro_R.toml, design_coro_RL.toml, design_thm_R.toml (usable with
simulate/thresholds --R FILE), and where the closed loop with each designed
coder stops converging (eq:DoS_rule and look-ahead attackers).  The full run
searches (model.section_v.BEYOND_SEARCH: the paper's R as the one start,
hybrid method, seed 0); --quick certifies the committed fixtures
model/data/beyond_*.toml (written by that same search) instead.

--quick limits the tightness search (fewer bisection steps, shorter horizon)
for tests.  Progress lines go to stderr with --progress (or when stderr is a
terminal): the six stages and each bisection step of the tightness search.
The figures, the design files, report.json and report.html are written together at
the end, all or nothing.

report.json keys: system, setup, rows (list of {quantity, label, paper, ours,
rel_diff, ok, note}), claims, constants, figures, simulations, tightness,
beyond_paper (N, search, designs, data_rate_limit, zoom_out_limits,
tightness, tightness_settings, figure, design_files, note), decision, timing
({constants, figures, simulations, tightness, beyond_paper, decision, total}
in seconds), all_ok.
"""

from __future__ import annotations

import json
import sys
import time

from verify.budget import time_limit
from verify.commands._common import (add_json_argument, add_progress_argument, add_timeout_argument,
                                     parse_timeout, print_json)
from verify.io import check_output_directory, write_directory
from verify.progress import progress_enabled

__all__ = ["add_arguments", "run", "FIGURES", "DESIGN_FILES", "DEFAULT_TIMEOUT", "OUTPUTS"]

FIGURES = ("fig_Nnud.png", "fig_Nnudf_3d.png", "fig_Nnudf_contour.png", "fig_Nnud_origin.png",
           "fig_stable.png", "fig_unstable.png", "fig_stable_freq.png", "fig_unstable_freq.png",
           "fig_Nnud_designed.png")
#: Design files of the "beyond the paper" section (``model.section_v.beyond_the_paper`` keys).
DESIGN_FILES = ("design_coro_R.toml", "design_coro_RL.toml", "design_thm_R.toml")
#: Every file written into --out.
OUTPUTS = FIGURES + DESIGN_FILES + ("report.json", "report.html")
#: Default --timeout: the full run takes about 55 s of CPU on the reference 2-core machine
#: (--quick about 15 s); ten minutes leave room for a loaded machine and stop a hopeless one.
DEFAULT_TIMEOUT = 600.0


def add_arguments(parser) -> None:
    parser.add_argument("--out", default="dosbench-report", metavar="DIR",
                        help="output directory (created; default ./dosbench-report)")
    parser.add_argument("--quick", action="store_true",
                        help="limit the tightness search (fewer bisection steps, shorter runs)")
    add_timeout_argument(parser, default=DEFAULT_TIMEOUT)
    add_progress_argument(parser)
    add_json_argument(parser)


def run(args) -> int:
    timeout = parse_timeout(args.timeout)
    # the output directory is checked before the work (it once failed only after 7 s of it)
    check_output_directory(args.out, list(OUTPUTS), "--out directory")
    show = progress_enabled(args.progress)

    def progress(message: str) -> None:
        if show:
            sys.stderr.write(f"dosbench reproduce: {message}\n")
            sys.stderr.flush()

    timing: dict[str, float] = {}
    stats: dict = {"stage": "[1/6] constants", "timing": timing}
    with time_limit(timeout, what="reproduce", stats=lambda: {**stats, "timing": dict(timing)}):
        doc, images, designs, rows, sims, tight, decision, beyond = _work(args, progress, stats, timing)
    write_directory(args.out, {**images, **designs, "report.json": json.dumps(doc, indent=2) + "\n",
                               "report.html": _html(doc, images)}, "--out directory")
    progress(f"wrote {len(images)} figures, report.html and report.json to {args.out} "
             f"({timing['total']:.1f} s)")
    if args.json:
        print_json(doc)
    else:
        _print_text(args, rows, sims, tight, decision, beyond)
    return 0 if doc["all_ok"] else 1


def _html(doc, images) -> str:
    from model import report

    return report.html_report(doc, images)


def _work(args, progress, stats, timing):
    """The six stages, under the command's time limit."""
    from model import plotting, report, section_v

    t_all = time.perf_counter()
    progress("[1/6] constants (design, three schemes, eta)")
    t = time.perf_counter()
    consts = section_v.section_v_constants()
    rows = section_v.paper_rows(consts)
    claims = section_v.paper_claims(consts)
    timing["constants"] = time.perf_counter() - t

    stats["stage"] = "[2/6] figures"
    progress("[2/6] figures fig:Nnud, fig:Nnudf, fig:Nnud_origin")
    t = time.perf_counter()
    data = plotting.least_N_data(consts["coro"], consts["thm"], consts["origin"], quick=args.quick)
    images: dict[str, bytes] = {}
    images["fig_Nnud.png"] = plotting.plot_least_N(
        data["fig:Nnud"], "least N vs nu_d, centre at output estimate (coro:simle_case)", "fig:Nnud")
    images["fig_Nnudf_3d.png"], images["fig_Nnudf_contour.png"] = \
        plotting.plot_least_N_surface(data["fig:Nnudf"])
    images["fig_Nnud_origin.png"] = plotting.plot_least_N(
        data["fig:Nnud_origin"], "least N vs nu_d, centre at origin (coro:simle_case_origin)",
        "fig:Nnud_origin")
    timing["figures"] = time.perf_counter() - t

    stats["stage"] = "[3/6] time responses"
    progress("[3/6] time responses fig:stable, fig:unstable, fig:stable_freq, fig:unstable_freq")
    t = time.perf_counter()
    sims = []
    for name, title, result, record in section_v.section_v_simulations(consts):
        images[name] = plotting.plot_run(result, title=title)
        sims.append(record)
    timing["simulations"] = time.perf_counter() - t

    stats["stage"] = "[4/6] empirical tightness (bisection)"
    progress("[4/6] empirical tightness (bisection" + (", quick" if args.quick else "") + ")")
    t = time.perf_counter()
    tight = section_v.section_v_tightness(consts, quick=args.quick, progress=progress)
    timing["tightness"] = time.perf_counter() - t

    stats["stage"] = "[5/6] beyond the paper"
    progress("[5/6] beyond the paper: designed coders (model.design"
             + (", committed fixtures certified" if args.quick else ", search") + "), tightness")
    t = time.perf_counter()
    beyond, found = section_v.beyond_the_paper(consts, quick=args.quick, progress=progress)
    data["fig:Nnud_designed"] = section_v.beyond_figure_data(consts, found, quick=args.quick)
    images["fig_Nnud_designed.png"] = plotting.plot_least_N_designed(data["fig:Nnud_designed"])
    from model.design import design_file_text

    designs = {f"design_{key}.toml": design_file_text(d) for key, d in found.items()}
    timing["beyond_paper"] = time.perf_counter() - t

    stats["stage"] = "[6/6] decision-procedure facts"
    progress("[6/6] decision-procedure facts and report")
    t = time.perf_counter()
    decision = section_v.decision_facts(consts)
    timing["decision"] = time.perf_counter() - t
    timing["total"] = time.perf_counter() - t_all
    doc = report.report_document(consts, rows, claims, data, list(images), sims, tight, decision,
                                 timing, beyond=beyond)
    return doc, images, designs, rows, sims, tight, decision, beyond


def _print_text(args, rows, sims, tight, decision, beyond) -> None:
    from pathlib import Path

    from model import report, section_v

    print(report.text_table(rows))
    bad = sum(not r["ok"] for r in rows)
    print(f"\n{len(rows) - bad} of {len(rows)} rows within {section_v.TOLERANCE:.0%} of the paper"
          + ("" if not bad else f"; {bad} MISMATCH(ES)"))
    for s in sims:
        print(f"{s['label']}: our run {'converges' if s['verdict']['converging'] else 'does not converge'}"
              f" (paper: {s['paper_says']})")
    for tt in tight:
        thr = tt["empirical_threshold"]
        print(f"tightness {tt['theorem']} ({tt['attacker']}): {tt['variable']} bound {tt['bound_ours']:.4f}"
              f" (paper {tt['bound_paper']}), closed loop stops converging at "
              + ("no bracket" if thr is None else f"~{thr:.4f}"))
    print(f"decision: max_varpi = {decision['max_varpi']}, worst time varpi=1..3: "
          f"{decision['worst_time']}")
    print()
    print(report.beyond_text(beyond))
    print(f"report: {Path(args.out) / 'report.html'}")
