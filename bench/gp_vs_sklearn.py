#!/usr/bin/python3
"""Side-by-side driver: this project's GP (build/bench/gp_vs_sklearn) against scikit-learn's
GaussianProcessRegressor on the SAME data, in two tables of equal work.

    OPENBLAS_NUM_THREADS=1 taskset -c 1 /usr/bin/python3 bench/gp_vs_sklearn.py
        [--bench build/bench/gp_vs_sklearn] [--quick] [--repetitions 5] [--markdown OUT.md]

1. Runs `gp_vs_sklearn --export_dir=TMP`: the C++ program writes every configuration's seeded
   data (n + 1 training rows, m queries) and its predictions after the (n+1)-th sample, computed
   both by the rank-one refresh (IncrementalPosterior, V in float) and by a fresh batch predict
   (GaussianProcess::predict, all double).
2. Runs the C++ timings (Google Benchmark, JSON, medians of --repetitions).
3. sklearn as its authors recommend for fixed hyper-parameters: GaussianProcessRegressor with
   the fixed kernel ConstantKernel(1, fixed) * Matern(l_exp^2, nu=0.5, fixed) (= eq. 19),
   alpha = 0.1 (sigma_n^2, so predict's std is the latent one), optimizer=None, targets centred
   by their mean (the prior mean of the paper's GP), predict(Xq, return_std=True).

Table 1, batch predict: C++ GaussianProcess::predict of all m queries on a fitted model vs
sklearn predict(return_std=True) on a fitted model. Agreement bar 1e-9.
Table 2, one new sample: C++ IncrementalPosterior::addSample (new sample + refreshed mean and
variance of all m queries) vs sklearn fit on the n + 1 rows + predict of all m (sklearn has no
incremental update). Agreement bar: the float path's stated bound (5e-5 N mean, 1e-6 N^2
variance; incremental_posterior.hpp).
Everything runs on one core (pin the driver with taskset; OPENBLAS_NUM_THREADS=1 is forced).
Times are medians of repetitions, CPU time (Google Benchmark cpu_time / Python process_time)
with wall time in parentheses: on a shared machine other load inflates the wall time more."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402
from sklearn.gaussian_process import GaussianProcessRegressor  # noqa: E402
from sklearn.gaussian_process.kernels import ConstantKernel, Matern  # noqa: E402

BATCH_BAR = 1e-9
# IncrementalPosterior::kMeanErrorBound_N and kVarianceErrorBound_N2
FLOAT_MEAN_BAR, FLOAT_VAR_BAR = 5e-5, 1e-6


def sklearn_gp(X, y, lengthscale):
    kernel = ConstantKernel(1.0, constant_value_bounds="fixed") * Matern(
        length_scale=lengthscale ** 2, length_scale_bounds="fixed", nu=0.5)
    gp = GaussianProcessRegressor(kernel=kernel, alpha=0.1, optimizer=None, normalize_y=False)
    mean = y.mean()
    gp.fit(X, y - mean)
    return gp, mean


def sklearn_predict(gp, mean, Xq, chunk=20000):
    # Chunks of 20k queries bound sklearn's m x n temporaries (800 MB at m = 100k, n = 1000);
    # the work is the same as one call.
    mu = np.empty(len(Xq))
    var = np.empty(len(Xq))
    for s in range(0, len(Xq), chunk):
        m, std = gp.predict(Xq[s:s + chunk], return_std=True)
        mu[s:s + chunk] = m + mean
        var[s:s + chunk] = std ** 2
    return mu, var


def median_of(fn, repeats):
    """Median (wall, cpu) seconds over repeats."""
    wall, cpu = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default="build/bench/gp_vs_sklearn")
    ap.add_argument("--quick", action="store_true", help="skip n = 1000 (slow on both sides)")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--markdown", help="also write the tables as Markdown")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        export = [args.bench, "--export_dir=" + tmp]
        if args.quick:
            export.append("--export_max_n=200")
        subprocess.run(export, check=True, stdout=sys.stderr)
        bench_filter = "BM_" if not args.quick else "n:(50|200)/|ForcePredictor"
        cpp_json = os.path.join(tmp, "cpp.json")
        subprocess.run([args.bench, "--benchmark_filter=" + bench_filter,
                        "--benchmark_out=" + cpp_json, "--benchmark_out_format=json",
                        "--benchmark_repetitions=%d" % args.repetitions,
                        "--benchmark_report_aggregates_only=true",
                        "--benchmark_min_time=0.3"], check=True, stdout=sys.stderr)
        with open(cpp_json) as f:
            cpp = {b["name"]: b for b in json.load(f)["benchmarks"]}

        def cpp_ms(name, field="cpu_time"):
            b = cpp.get(name + "_median")
            if b is None:
                return float("nan")
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            return b[field] * scale

        rows = []
        with open(os.path.join(tmp, "manifest.txt")) as f:
            configs = [line.split() for line in f if line.strip()]
        for n, d, m, l in configs:
            n, d, m, l = int(n), int(d), int(m), float(l)
            p = os.path.join(tmp, "n%d_d%d_m%d_" % (n, d, m))
            X = np.fromfile(p + "X.f64").reshape(n + 1, d)
            y = np.fromfile(p + "y.f64")
            Xq = np.fromfile(p + "Xq.f64").reshape(m, d)
            mean_inc, var_inc = np.fromfile(p + "mean_inc.f64"), np.fromfile(p + "var_inc.f64")
            mean_b, var_b = np.fromfile(p + "mean_batch.f64"), np.fromfile(p + "var_batch.f64")
            gp, ym = sklearn_gp(X, y, l)
            mu, var = sklearn_predict(gp, ym, Xq)
            repeats = args.repetitions if n * m <= 2e7 else max(1, args.repetitions // 2)
            t_fit_predict = median_of(lambda: sklearn_predict(*sklearn_gp(X, y, l), Xq), repeats)
            t_predict = median_of(lambda: sklearn_predict(gp, ym, Xq), repeats)
            key = "n:%d/d:%d/m:%d" % (n, d, m)
            rows.append({
                "n": n, "d": d, "m": m,
                "dmean_inc": float(np.abs(mean_inc - mu).max()),
                "dvar_inc": float(np.abs(var_inc - var).max()),
                "dmean_batch": float(np.abs(mean_b - mu).max()),
                "dvar_batch": float(np.abs(var_b - var).max()),
                "cpp_refresh": (cpp_ms("BM_RefreshPosterior/" + key),
                                cpp_ms("BM_RefreshPosterior/" + key, "real_time")),
                "cpp_predict": (cpp_ms("BM_FullPredict/" + key),
                                cpp_ms("BM_FullPredict/" + key, "real_time")),
                "sk_refit_predict": (t_fit_predict[1] * 1e3, t_fit_predict[0] * 1e3),
                "sk_predict": (t_predict[1] * 1e3, t_predict[0] * 1e3),
            })
            print("done " + key, file=sys.stderr)

    def t(pair, digits=1):
        return "%.*f (%.*f)" % (digits, pair[0], digits, pair[1])

    lines = ["Table 1: batch predict of all m queries on a fitted model (medians of %d; CPU ms, "
             "wall in parentheses)" % args.repetitions, "",
             "| n | d | m | max abs dmean / dvar, C++ vs sklearn | C++ GaussianProcess::predict [ms] | "
             "sklearn predict(return_std=True) [ms] | sklearn / C++ |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %d | %d | %.1e / %.1e | %s | %s | %.1fx |" % (
            r["n"], r["d"], r["m"], r["dmean_batch"], r["dvar_batch"], t(r["cpp_predict"]),
            t(r["sk_predict"]), r["sk_predict"][0] / r["cpp_predict"][0]))
    lines += ["", "Table 2: one new sample, then the mean and variance of all m queries (medians of "
              "%d; CPU ms, wall in parentheses)" % args.repetitions, "",
              "| n | d | m | max abs dmean / dvar, C++ (V in float) vs sklearn | "
              "C++ IncrementalPosterior::addSample [ms] | sklearn fit + predict [ms] | "
              "sklearn / C++ |",
              "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %d | %d | %d | %.1e / %.1e | %s | %s | %.0fx |" % (
            r["n"], r["d"], r["m"], r["dmean_inc"], r["dvar_inc"], t(r["cpp_refresh"], 2),
            t(r["sk_refit_predict"]), r["sk_refit_predict"][0] / r["cpp_refresh"][0]))
    for n in (200, 1000):
        fp = cpp.get("BM_ForcePredictorNewHapticCell/n:%d/iterations:100_median" % n)
        if fp:
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[fp["time_unit"]]
            lines += ["", "ForcePredictor, one new haptic cell + fresh predictions of %d obstacle "
                      "cells (%d distinct A^AB descriptors, mean over n = %d -> %d): %.3f ms "
                      "(%.3f ms wall)" % (fp["obstacle_cells"], fp["distinct_descriptors"], n,
                                          fp["final_n"], fp["cpu_time"] * scale,
                                          fp["real_time"] * scale)]
    ra = cpp.get("BM_ForcePredictorReadAllCells_median")
    if ra:
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[ra["time_unit"]]
        lines += ["", "ForcePredictor, reading all %d cells' predictions: %.2f ms (%.2f ms wall)" % (
            ra["cells"], ra["cpu_time"] * scale, ra["real_time"] * scale)]
    text = "\n".join(lines)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text + "\n")
    worst_batch = max(max(r["dmean_batch"], r["dvar_batch"]) for r in rows)
    worst_mean_inc = max(r["dmean_inc"] for r in rows)
    worst_var_inc = max(r["dvar_inc"] for r in rows)
    print("\nworst disagreement with sklearn: batch %.2e (bar %.0e); refresh mean %.2e (bar %.0e), "
          "variance %.2e (bar %.0e)" % (worst_batch, BATCH_BAR, worst_mean_inc, FLOAT_MEAN_BAR,
                                        worst_var_inc, FLOAT_VAR_BAR))
    ok = (worst_batch <= BATCH_BAR and worst_mean_inc <= FLOAT_MEAN_BAR
          and worst_var_inc <= FLOAT_VAR_BAR)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
