#!/usr/bin/env python3
"""Known-answer tests of the campaign report's shape of P_>(omega_s) (tools/campaign/report.py).

The ratio x_0.1/x_0.5 (x_P: where P_> falls to P) of analytic curves tabulated on the
grid voro-analyze writes (0.001 to 10, 20 points per decade): an exponential gives
ln 10 / ln 2, a stretched exponential (ln 10 / ln 2)^(1/beta), a rescaled omega_s the same
ratio, a common prefactor q the ratio of ln(q/0.1) to ln(q/0.5); a table that never reaches
0.1 none. Then a campaign directory of synthetic packings: curves that differ only by
their omega_s scale pass the report's test of equal shape (p near 1), a point with a
fatter tail fails it, the report prints the table, and a table with a value that is not a
number stops the report with the file and row named and nothing written.

Run by ctest (label 'unit'). Usage: test_campaign_report.py --source REPO
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

from pycheck import FAILS, check  # the helper beside this script


GRID = [10 ** (-3 + k / 20) for k in range(81)]  # voro-analyze's default omega_s grid


def table(f, scale=1.0):
    return [(x, f(x / scale)) for x in GRID]


def known_answers(report):
    exp_ratio = math.log(10) / math.log(2)
    r = report.shape_ratio(table(lambda x: math.exp(-x)))
    check(abs(r - exp_ratio) < 2e-3 * exp_ratio, f"exponential: ratio {r:.5f} = ln10/ln2 = {exp_ratio:.5f}")
    for c in (0.3, 2.7):
        rc = report.shape_ratio(table(lambda x: math.exp(-x), c))
        check(abs(rc - r) < 2e-3 * r, f"omega_s scaled by {c}: ratio {rc:.5f} unchanged ({r:.5f})")
    for beta in (0.8, 1.25):
        rb = report.shape_ratio(table(lambda x: math.exp(-x ** beta), 0.5))
        want = exp_ratio ** (1 / beta)
        check(abs(rb - want) < 3e-3 * want, f"stretched exponential beta {beta}: ratio {rb:.5f}, want {want:.5f}")
    q = 0.9
    rq = report.shape_ratio(table(lambda x: q * math.exp(-x), 0.4))
    want = math.log(q / 0.1) / math.log(q / 0.5)
    check(abs(rq - want) < 3e-3 * want, f"prefactor q = {q}: ratio {rq:.5f}, want {want:.5f}")
    check(report.shape_ratio(table(lambda x: math.exp(-x), 100.0)) is None,
          "a table that ends above P_> = 0.1 has no ratio")
    x = report.omega_s_at(table(lambda x: math.exp(-x)), 0.5)
    check(abs(x - math.log(2)) < 2e-3, f"x_0.5 of exp(-x): {x:.5f} = ln 2")


RESULT_COLS = ["id", "seed", "at_rest", "stop_reason", "Ad", "mu_f", "phi", "omega", "Z", "Z_err"]


def write_campaign(d, curves):
    """curves: {(ad, mu, seed): function} -> results.csv, results_at_rest.csv, runs/<id>/pgt.csv."""
    rows = []
    for (ad, mu, seed), f in sorted(curves.items()):
        rid = f"ad{ad:g}_mu{mu:g}_s{seed}"
        os.makedirs(os.path.join(d, "runs", rid))
        with open(os.path.join(d, "runs", rid, "pgt.csv"), "w") as out:
            out.write("# synthetic\nomega_s,P_greater,P_greater_err,density\n")
            for x, p in table(f):
                out.write(f"{x!r},{p!r},0,0\n")
        rows.append([rid, str(seed), "1", "at_rest", f"{ad:g}", f"{mu:g}", "0.5", "1.0", "4.0", "0.01"])
    for name in ("results.csv", "results_at_rest.csv"):
        with open(os.path.join(d, name), "w") as out:
            out.write(",".join(RESULT_COLS) + "\n" + "".join(",".join(r) + "\n" for r in rows))


def campaign_test(report, src):
    grid = {"ad": [48.0], "mu_f": [1e-3, 1.0], "seed": [1, 2], "n": 10}
    exp = lambda s: (lambda x: math.exp(-x / s))
    fat = lambda s: (lambda x: math.exp(-(x / s) ** 0.8))
    with tempfile.TemporaryDirectory() as d:
        same = os.path.join(d, "same")
        # seeds differ a little in scale and shape; the two mu_f by a factor 3 in scale only
        sx = lambda s, b: (lambda x: math.exp(-(x / s) ** b))
        write_campaign(same, {(48.0, 1e-3, 1): sx(0.5, 1.02), (48.0, 1e-3, 2): sx(0.52, 0.98),
                              (48.0, 1.0, 1): sx(1.5, 0.98), (48.0, 1.0, 2): sx(1.6, 1.02)})
        c = report.Campaign(same, grid)
        t = c.shape_test(48.0)
        check(t is not None and t[2] > 0.5, f"curves that differ only in scale: equal shape, p = {t and t[2]:.3g}")
        fatter = os.path.join(d, "fatter")
        write_campaign(fatter, {(48.0, 1e-3, 1): exp(0.5), (48.0, 1e-3, 2): lambda x: math.exp(-(x / 0.52) ** 1.02),
                                (48.0, 1.0, 1): fat(1.5), (48.0, 1.0, 2): lambda x: math.exp(-(x / 1.6) ** 0.78)})
        c = report.Campaign(fatter, grid)
        t = c.shape_test(48.0)
        check(t is not None and t[2] < 1e-3 and t[4].mu == 1.0,
              f"a fatter tail at mu_f = 1: shapes differ, p = {t and t[2]:.3g}, highest at mu_f = {t and t[4].mu:g}")
        out = os.path.join(d, "REPORT.md")
        p = subprocess.run([sys.executable, os.path.join(src, "tools/campaign/report.py"), "--results-dir", fatter,
                            "--grid", json.dumps(grid), "--out", out], capture_output=True, text=True)
        check(p.returncode == 0, f"report.py on the synthetic campaign exits 0 ({p.stderr.strip()[-200:]})")
        text = open(out).read() if os.path.exists(out) else ""
        check("## Shape of P_>(omega_s)" in text and "- Ad = 48: over the 2 measured points" in text,
              "the report prints the shape table and the test of Ad = 48")
        # A table with a value that is not a number: a clear error, no report written.
        bad = os.path.join(fatter, "runs", "ad48_mu1_s2", "pgt.csv")
        with open(bad, "a") as f:
            f.write("12.5,abc,0,0\n")
        out2 = os.path.join(d, "REPORT2.md")
        p = subprocess.run([sys.executable, os.path.join(src, "tools/campaign/report.py"), "--results-dir", fatter,
                            "--grid", json.dumps(grid), "--out", out2], capture_output=True, text=True)
        check(p.returncode != 0 and bad in p.stderr and "data row 82" in p.stderr and "Traceback" not in p.stderr
              and not os.path.exists(out2),
              f"a non-numeric P_greater: exit {p.returncode}, file and row named, no report ({p.stderr.strip()[-160:]})")


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--source", required=True)
    args = a.parse_args()
    sys.path.insert(0, os.path.join(args.source, "tools/campaign"))
    import report
    known_answers(report)
    campaign_test(report, args.source)
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
