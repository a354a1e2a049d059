#!/usr/bin/env python3
"""End-to-end test of the campaign workflow (tools/campaign) on its tiny grid.

  1. the tiny grid (2 Ad x 2 mu_f x 1 seed, N = 100) through snakemake: one pooled row
     per packing with its provenance, the fits, the figures, REPORT.md with
     'not measured' where the grid has no data;
  2. a rerun has nothing to do, also without the work directory (a fresh clone);
  3. a packing whose row and snapshot are deleted is made again, and only that packing,
     resumed from its checkpoint;
  4. a packing killed mid-run (snakemake, wrapper and dem-pack: SIGKILL) resumes from
     its checkpoint on the next run;
  5. packings that stop before rest (a step limit) are pooled as 'not at rest', kept out
     of the fits, and the report says 'not measured'.

Run by ctest (label 'campaign'); exit 77 (skipped) when snakemake is not installed.
Usage: test_campaign.py --bin BUILD/bin --source REPO
"""
import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from pycheck import FAILS, check  # the helper beside this script


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


class Workflow:
    def __init__(self, src, tmp, bin_dir, name, extra=""):
        self.src, self.tmp = src, tmp
        self.results, self.work = os.path.join(tmp, name, "results"), os.path.join(tmp, name, "work")
        self.extra = os.path.join(tmp, f"{name}.yaml")
        with open(self.extra, "w") as f:
            f.write(f"results: {self.results}\nwork: {self.work}\nbin: {bin_dir}\n{extra}")

    def args(self, *more):
        return ["snakemake", "-s", os.path.join(self.src, "tools/campaign/Snakefile"),
                "--configfile", os.path.join(self.src, "tools/campaign/config-tiny.yaml"), self.extra,
                *more]

    def run(self, *more, check_rc=True):
        t = time.time()
        p = subprocess.run(self.args(*more), cwd=self.tmp, capture_output=True, text=True)
        print(f"     snakemake {' '.join(more)}: exit {p.returncode} in {time.time() - t:.0f} s", flush=True)
        if check_rc and p.returncode != 0:
            print(p.stdout[-3000:], p.stderr[-5000:])
        return p

    def jobs(self):
        """{rule: count} of what a dry run would do."""
        p = self.run("-n", "--quiet", "rules")
        out = {}
        for line in p.stdout.splitlines():
            f = line.split()
            if len(f) >= 2 and f[1].isdigit() and f[0] not in ("total", "job"):
                out[f[0]] = int(f[1])
        return out

    def log(self, run):
        with open(os.path.join(self.work, "logs", f"{run}.log")) as f:
            return f.read()


RUNS = ["ad24_mu1_s1", "ad24_mu10_s1", "ad48_mu1_s1", "ad48_mu10_s1"]
PROVENANCE = ["dem_pack_version", "git_commit", "stiffness_reduction", "r_p", "w", "theta_crit", "e",
              "stop_reason", "steps", "cpu_seconds", "seed", "at_rest"]


def phase_grid(wf):
    p = wf.run("--cores", "2")
    if not check(p.returncode == 0, "the tiny grid runs to the end"):
        return
    res = rows(os.path.join(wf.results, "results.csv"))
    check(sorted(r["id"] for r in res) == sorted(RUNS), "results.csv: one row per packing of the grid")
    check(all(c in res[0] for c in PROVENANCE), "results.csv: every parameter and its provenance")
    check(all(float(r["cpu_seconds"]) > 0 and r["dem_pack_version"] and len(r["git_commit"]) == 40
              for r in res), "results.csv: CPU seconds, dem-pack version and commit filled in")
    check(all((r["at_rest"] == "1") == (r["stop_reason"] == "at rest") for r in res),
          "results.csv: at_rest agrees with the snapshot's stop reason")
    check(all(0 <= float(r["crystalline_fraction"]) <= 1 and 0 < float(r["q6_mean"]) < 1 for r in res),
          "results.csv: the bond order of every packing (q6_mean, crystalline_fraction)")
    rest = rows(os.path.join(wf.results, "results_at_rest.csv"))
    check(len(rest) == sum(r["at_rest"] == "1" for r in res), "results_at_rest.csv: the packings at rest only")
    for run in RUNS:
        for f in ("row.csv", "pgt.csv", "summary.json", "pack.json"):
            check(os.path.exists(os.path.join(wf.results, "runs", run, f)), f"runs/{run}/{f}")
    for run in RUNS:  # the four corners of the grid are kept
        snap = os.path.join(wf.results, "snapshots", f"{run}.h5")
        check(os.path.exists(snap) and os.path.getsize(snap) < 1_000_000, f"snapshots/{run}.h5 kept, < 1 MB")
    check(os.path.exists(os.path.join(wf.results, "fits", "fits.json")), "fits/fits.json")
    # fit-eos draws a collapse figure per usable collapse fit (fig3_collapse_<k>, k its index
    # among the collapse fits: 0 is Ad = 24, 1 is Ad = 48). At N = 100 both packings of one Ad
    # can have the same Z, which leaves gamma undetermined, so which of them is usable depends
    # on the packings; at least one must be, and the report must follow fits.json either way.
    with open(os.path.join(wf.results, "fits", "fits.json")) as f:
        collapse = [x for x in json.load(f)["fits"] if x["fit"] == "collapse"]
    usable = {k for k, x in enumerate(collapse) if x["usable"]}
    check(len(collapse) == 2 and usable, "fits.json: a collapse fit per Ad, at least one usable")
    figs = ["fig1a_phi_mu", "fig2b_omega_z", "fig4_equilibrium"] + [f"fig3_collapse_{k}" for k in sorted(usable)]
    for fig in figs:
        for ext in ("png", "svg"):
            check(os.path.exists(os.path.join(wf.results, "figures", f"{fig}.{ext}")), f"figures/{fig}.{ext}")
    with open(os.path.join(wf.results, "REPORT.md")) as f:
        rep = f.read()
    claims = [l for l in rep.splitlines() if l.startswith("| C")]
    check(len(claims) == 21, f"REPORT.md: one row per claim (21), found {len(claims)}")
    check("not measured: Ad = 0.96 not in the grid" in rep, "REPORT.md: 'not measured' where the grid has no data")
    fig3a = ("![fig. 3a](./figures/fig3_collapse_1.png)" in rep if 1 in usable
             else "**Fig. 3a**: P_>(omega_s) against omega_s Z^gamma, Ad = 48, with the master curve (fit-eos): "
                  "not drawn yet" in rep)
    check("![fig. 4](" in rep and fig3a,
          "REPORT.md: figures embedded as images (fig. 3a, fit-eos's collapse at Ad = 48, when it is usable)")
    check("## Explanations of disagreements" in rep, "REPORT.md: a marked place for the lead's explanations")
    # Every packing at rest appears in the values table with its phi (three decimals).
    values = rep.split("## Values so far", 1)[-1].split("## Provenance", 1)[0]
    at_rest = rows(os.path.join(wf.results, "results_at_rest.csv"))
    check("## Values so far" in rep and at_rest and
          all(f"{1.0 / (1.0 + float(r['omega'])):.3f} / {float(r['Z']):.2f} (1)" in values for r in at_rest),
          "REPORT.md: the values table shows every packing at rest (one seed per point here)")


def phase_rerun(wf):
    p = wf.run("-n")
    check(p.returncode == 0 and "Nothing to be done" in p.stdout + p.stderr, "a rerun has nothing to do")
    # A fresh clone has the committed results but not the work directory (snapshots,
    # checkpoints): nothing is redone either.
    away = wf.work + ".away"
    os.rename(wf.work, away)
    try:
        p = wf.run("-n")
        check(p.returncode == 0 and "Nothing to be done" in p.stdout + p.stderr,
              "without the work directory (a fresh clone) a rerun has nothing to do")
    finally:
        os.rename(away, wf.work)


def phase_deleted_snapshot(wf):
    victim = "ad48_mu10_s1"
    before = {r["id"]: r for r in rows(os.path.join(wf.results, "results.csv"))}
    os.unlink(os.path.join(wf.work, "packings", f"{victim}.h5"))
    check(wf.jobs() == {}, "deleted snapshot alone: its committed row stands, nothing to redo")
    os.unlink(os.path.join(wf.results, "runs", victim, "row.csv"))
    jobs = wf.jobs()
    check(jobs.get("pack") == 1, f"deleted snapshot: exactly one packing to redo (dry run: {jobs})")
    if not check(wf.run("--cores", "2").returncode == 0, "deleted snapshot: the rerun succeeds"):
        return
    check(wf.log(victim).count("== attempt") == 2 and "resumed from" in wf.log(victim),
          "deleted snapshot: remade by resuming from its checkpoint")
    others = [r for r in RUNS if r != victim]
    check(all(wf.log(r).count("== attempt") == 1 for r in others), "deleted snapshot: no other packing redone")
    after = {r["id"]: r for r in rows(os.path.join(wf.results, "results.csv"))}
    check(all(before[victim][k] == after[victim][k] for k in ("phi", "omega", "Z", "steps")),
          "deleted snapshot: the resumed packing is the same packing (phi, omega, Z, steps)")
    check(after[victim]["attempts"] == "2" and after[victim]["resumed"] == "1",
          "deleted snapshot: its row records 2 attempts, resumed")
    check(wf.run("-n").returncode == 0 and wf.jobs() == {}, "after the redo, nothing left to do")


def phase_kill(wf, run="ad48_mu10_s1"):
    target = os.path.join(wf.work, "packings", f"{run}.h5")
    ck = os.path.join(wf.work, "checkpoints", f"{run}.ck")
    proc = subprocess.Popen(wf.args("--cores", "1", target), cwd=wf.tmp, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while not os.path.exists(ck) and proc.poll() is None and time.time() - t0 < 120:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # as when a session ends: nothing gets to clean up
    proc.wait()
    if not check(os.path.exists(ck) and not os.path.exists(target),
                 "killed run: a checkpoint and no snapshot are left"):
        return
    wf.run("--unlock")
    p = wf.run("--cores", "1", "--rerun-incomplete", target)
    check(p.returncode == 0 and os.path.exists(target), "killed run: the rerun makes the snapshot")
    log = wf.log(run)
    check(log.count("== attempt") == 2 and "resumed from" in log, "killed run: resumed from its checkpoint")


def phase_not_at_rest(wf):
    p = wf.run("--cores", "2")
    if not check(p.returncode == 0, "packings stopped by a step limit: the workflow still ends"):
        return
    res = rows(os.path.join(wf.results, "results.csv"))
    check(len(res) == 4 and all(r["at_rest"] == "0" and r["stop_reason"] == "step limit" and r["exit_code"] == "7"
                                for r in res), "not at rest: pooled with at_rest = 0, stop reason, exit code 7")
    check(rows(os.path.join(wf.results, "results_at_rest.csv")) == [], "not at rest: none enters the fits")
    with open(os.path.join(wf.results, "REPORT.md")) as f:
        rep = f.read()
    claims = [l for l in rep.splitlines() if l.startswith("| C")]
    check(len(claims) == 21 and all("not measured" in l for l in claims),
          "not at rest: REPORT.md says 'not measured' for every claim")
    check("no packing at rest" in rep and all(f"{r} (step limit" in rep for r in RUNS),
          "not at rest: REPORT.md names the packings not at rest and why")


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--bin", required=True)
    a.add_argument("--source", required=True)
    a.add_argument("--keep", action="store_true", help="keep the temporary directory")
    o = a.parse_args()
    if shutil.which("snakemake") is None:
        print("SKIP: snakemake is not installed (bash .ci/install-deps installs it)")
        return 77
    for t in ("dem-pack", "voro-analyze", "fit-eos"):
        if not os.access(os.path.join(o.bin, t), os.X_OK):
            print(f"FAIL {o.bin}/{t} not built")
            return 1
    tmp = tempfile.mkdtemp(prefix="campaign-test-")
    t0 = time.time()
    try:
        src, b = os.path.abspath(o.source), os.path.abspath(o.bin)
        grid = Workflow(src, tmp, b, "grid")
        phase_grid(grid)
        if not FAILS:
            phase_rerun(grid)
            phase_deleted_snapshot(grid)
        # N = 400 and a step limit: a window of a few seconds to kill in, and a bounded run.
        phase_kill(Workflow(src, tmp, b, "kill", "n: 400\ndem-pack:\n  max-steps: 200000\n"))
        phase_not_at_rest(Workflow(src, tmp, b, "stuck", "dem-pack:\n  max-steps: 20000\n"))
    finally:
        print(f"{len(FAILS)} failure(s) in {time.time() - t0:.0f} s; files in {tmp}" if o.keep or FAILS
              else f"{len(FAILS)} failure(s) in {time.time() - t0:.0f} s")
        if not (o.keep or FAILS):
            shutil.rmtree(tmp)
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
