#!/usr/bin/python3
"""Side-by-side driver: this project's GP (build/bench/gp_vs_sklearn) against scikit-learn's
GaussianProcessRegressor on the SAME data.

    OPENBLAS_NUM_THREADS=1 /usr/bin/python3 bench/gp_vs_sklearn.py [--bench build/bench/gp_vs_sklearn]
        [--quick] [--markdown OUT.md]

1. Runs `gp_vs_sklearn --export_dir=TMP`: the C++ program writes every configuration's seeded
   data (n + 1 training rows, m queries) and its predictions after the (n+1)-th sample, computed
   both by the rank-one refresh (IncrementalPosterior) and by a fresh batch predict.
2. Runs the C++ timings (Google Benchmark, JSON).
3. Fits sklearn on the same n + 1 rows: kernel ConstantKernel(1, fixed) * Matern(l_exp^2,
   nu=0.5, fixed) (= eq. 19), alpha = 0.1 (sigma_n^2, so predict's std is the latent one),
   optimizer=None, targets centred by their mean (the prior mean of eq. 19's GP); times
   fit + predict of all m queries (what sklearn must redo after every new sample) and predict
   alone, and reports the max abs difference of mean and variance.
Everything runs on one core (OPENBLAS_NUM_THREADS=1 is forced for sklearn)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402
from sklearn.gaussian_process import GaussianProcessRegressor  # noqa: E402
from sklearn.gaussian_process.kernels import ConstantKernel, Matern  # noqa: E402


def sklearn_gp(X, y, lengthscale):
    kernel = ConstantKernel(1.0, constant_value_bounds="fixed") * Matern(
        length_scale=lengthscale ** 2, length_scale_bounds="fixed", nu=0.5)
    gp = GaussianProcessRegressor(kernel=kernel, alpha=0.1, optimizer=None, normalize_y=False)
    mean = y.mean()
    gp.fit(X, y - mean)
    return gp, mean


def sklearn_predict(gp, mean, Xq, chunk=20000):
    mu = np.empty(len(Xq))
    var = np.empty(len(Xq))
    for s in range(0, len(Xq), chunk):
        m, std = gp.predict(Xq[s:s + chunk], return_std=True)
        mu[s:s + chunk] = m + mean
        var[s:s + chunk] = std ** 2
    return mu, var


def best_of(fn, repeats):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", default="build/bench/gp_vs_sklearn")
    ap.add_argument("--quick", action="store_true", help="skip n = 1000 (slow on both sides)")
    ap.add_argument("--markdown", help="also write the table as Markdown")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.bench, "--export_dir=" + tmp], check=True, stdout=subprocess.DEVNULL)
        bench_filter = "BM_" if not args.quick else "n:(50|200)/"
        cpp_json = os.path.join(tmp, "cpp.json")
        subprocess.run([args.bench, "--benchmark_filter=" + bench_filter,
                        "--benchmark_out=" + cpp_json, "--benchmark_out_format=json",
                        "--benchmark_min_time=0.3"], check=True, stdout=sys.stderr)
        with open(cpp_json) as f:
            cpp = {b["name"]: b for b in json.load(f)["benchmarks"]}

        def cpp_ms(name):
            b = cpp.get(name)
            if b is None:
                return float("nan")
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            return b["real_time"] * scale

        rows = []
        with open(os.path.join(tmp, "manifest.txt")) as f:
            configs = [line.split() for line in f if line.strip()]
        for n, d, m, l in configs:
            n, d, m, l = int(n), int(d), int(m), float(l)
            if args.quick and n >= 1000:
                continue
            p = os.path.join(tmp, "n%d_d%d_m%d_" % (n, d, m))
            X = np.fromfile(p + "X.f64").reshape(n + 1, d)
            y = np.fromfile(p + "y.f64")
            Xq = np.fromfile(p + "Xq.f64").reshape(m, d)
            mean_inc, var_inc = np.fromfile(p + "mean_inc.f64"), np.fromfile(p + "var_inc.f64")
            mean_b, var_b = np.fromfile(p + "mean_batch.f64"), np.fromfile(p + "var_batch.f64")
            gp, ym = sklearn_gp(X, y, l)
            mu, var = sklearn_predict(gp, ym, Xq)
            repeats = 3 if n * m <= 2e7 else 1
            t_fit_predict = best_of(lambda: sklearn_predict(*sklearn_gp(X, y, l), Xq), repeats)
            t_predict = best_of(lambda: sklearn_predict(gp, ym, Xq), repeats)
            key = "n:%d/d:%d/m:%d" % (n, d, m)
            refresh = cpp_ms("BM_RefreshPosterior/" + key)
            rows.append({
                "n": n, "d": d, "m": m,
                "dmean_inc": float(np.abs(mean_inc - mu).max()),
                "dvar_inc": float(np.abs(var_inc - var).max()),
                "dmean_batch": float(np.abs(mean_b - mu).max()),
                "dvar_batch": float(np.abs(var_b - var).max()),
                "cpp_add_us": cpp_ms("BM_GpAdd/n:%d/d:%d" % (n, d)) * 1e3,
                "cpp_refresh_ms": refresh,
                "cpp_predict_ms": cpp_ms("BM_FullPredict/" + key),
                "sk_refit_predict_ms": t_fit_predict * 1e3,
                "sk_predict_ms": t_predict * 1e3,
                "speedup": t_fit_predict * 1e3 / refresh,
            })
            print("done " + key, file=sys.stderr)
        fp = cpp.get("BM_ForcePredictorNewHapticCell/n:200")

    header = ("| n | d | m | max abs dmean (inc / batch vs sklearn) | max abs dvar (inc / batch) | "
              "C++ add one sample [us] | C++ new sample + refreshed posterior [ms] | "
              "C++ full predict [ms] | sklearn refit + predict [ms] | sklearn predict [ms] | "
              "speed-up (sklearn refit+predict / C++ refresh) |")
    lines = [header, "|" + "---|" * 11]
    for r in rows:
        lines.append("| %d | %d | %d | %.1e / %.1e | %.1e / %.1e | %.1f | %.2f | %.1f | %.1f | %.1f | %.0fx |" % (
            r["n"], r["d"], r["m"], r["dmean_inc"], r["dmean_batch"], r["dvar_inc"], r["dvar_batch"],
            r["cpp_add_us"], r["cpp_refresh_ms"], r["cpp_predict_ms"], r["sk_refit_predict_ms"],
            r["sk_predict_ms"], r["speedup"]))
    if fp:
        lines.append("")
        lines.append("ForcePredictor, one new haptic cell + fresh predictions of %d obstacle cells "
                     "(%d distinct A^AB descriptors, n = 200 -> %d): %.2f ms" % (
                         fp["obstacle_cells"], fp["distinct_descriptors"], fp["final_n"],
                         fp["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[fp["time_unit"]]))
    text = "\n".join(lines)
    print(text)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text + "\n")
    worst = max(max(r["dmean_inc"], r["dvar_inc"], r["dmean_batch"], r["dvar_batch"]) for r in rows)
    print("\nworst disagreement with sklearn: %.2e (target 1e-9)" % worst)
    return 0 if worst <= 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
