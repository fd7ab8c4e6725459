#!/usr/bin/env python3
"""Coverage study of the uncertainty of `mjls identify --modes 2` on logs
without a mode column (docs/identification.md, "Coverage study of the uncertainty").

M independent logs are simulated from a known truth (the acceptance setup of
scripts/identify_unlabeled_acceptance.sh: a person and robot no test uses,
500 Hz, dwell 0.8-3 s, 16384-count encoder, 2 N force noise, 0.5 % force
outliers); the mode column is cut and each log is identified with
`--bootstrap B`. Per mode and parameter the script compares

  - the empirical SD of the estimates over the M logs (the truth about their spread),
  - the median bootstrap SD and the median output-error (HAC) standard error,
  - the coverage of the true value by the 95 % intervals: the output-error
    (HAC) one, the bootstrap one the binary reports (estimate * exp(+-1.96 s_log)
    since the fix, percentiles before) and estimate +- 1.96 bootstrap SD,

and prints a Markdown table (Monte Carlo error of a coverage near 95 %:
sqrt(0.95 * 0.05 / M)). Works with the binaries before and after the
bootstrap fix (it reads the segmentation-known errors from
"uncertainty.output_error" when "uncertainty.std" is "bootstrap", else the
bootstrap ones from "bootstrap.modes").

With --labeled the logs keep their mode column and are identified without
--modes and --bootstrap (the labeled output-error fit): only its standard
errors (--covariance filtered|hac|white) are studied.

usage: scripts/identify_bootstrap_coverage.py [--logs M] [--bootstrap B]
           [--duration S] [--jobs J] [--first-seed N] [--out DIR]
           [--labeled] [--covariance NAME] [--outlier-rate R]
       (MJLS: the binary, default build/release/apps/mjls)
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

PERSON = os.path.join(os.path.dirname(os.path.abspath(__file__)), "identify_unlabeled_person.yaml")
TRUTH = [{"J_h": 0.015, "C_h": 0.6, "K_h": 25.0}, {"J_h": 0.05, "C_h": 2.5, "K_h": 120.0}]  # by increasing K_h
NAMES = ("J_h", "C_h", "K_h")
Z95 = 1.959963984540054


def run_one(mjls, out, seed, duration, replicates, outlier_rate, labeled, covariance):
    truth_csv, raw_csv, json_path = (os.path.join(out, f"{name}_{seed}.{ext}")
                                     for name, ext in (("truth", "csv"), ("raw", "csv"), ("id", "json")))
    subprocess.run([mjls, "simulate", "--log", truth_csv, "--scenario", os.path.join(out, "person.yaml"),
                    "--duration", str(duration), "--sample-rate", "500", "--segment-min", "0.8",
                    "--segment-max", "3", "--initial-mode", "0", "--encoder-counts", "16384",
                    "--force-noise", "2", "--outlier-rate", str(outlier_rate), "--seed", str(seed), "--quiet"],
                   check=True)
    command = [mjls, "identify", raw_csv, "--scenario", os.path.join(out, "person.yaml"), "--json", json_path,
               "--threads", "1", "--quiet"] + (["--covariance", covariance] if covariance else [])
    if labeled:
        os.replace(truth_csv, raw_csv)
    else:
        with open(truth_csv) as f, open(raw_csv, "w", newline="") as g:
            rows = csv.reader(f)
            writer = csv.writer(g)
            for row in rows:
                writer.writerow(row[:1] + row[2:])  # drop the mode column
        command += ["--modes", "2", "--bootstrap", str(replicates), "--seed", str(seed)]
    result = subprocess.run(command, capture_output=True, text=True)
    for path in (truth_csv, raw_csv):
        if os.path.exists(path):
            os.remove(path)
    if result.returncode != 0:
        return seed, None
    with open(json_path) as f:
        return seed, json.load(f)


def summarise_labeled(fits, duration, outlier_rate):
    m = len(fits)
    lines = [f"{m} labeled logs of {duration:g} s, outlier rate {outlier_rate:g}; "
             f"coverage Monte Carlo error ±{100 * math.sqrt(0.95 * 0.05 / m):.1f} points",
             "",
             "| mode | parameter | truth | mean error / SD | empirical SD | median SE | coverage 95 % CI |",
             "|---|---|---|---|---|---|---|"]
    for mode in range(2):  # the log's labels follow the scenario's human_modes: stiff first
        for name in NAMES:
            truth = TRUTH[1 - mode][name]
            est = [j["modes"][mode][name] for j in fits]
            se = [j["modes"][mode]["std"][name] for j in fits]
            cover = sum(j["modes"][mode]["ci95"][name][0] <= truth <= j["modes"][mode]["ci95"][name][1] for j in fits)
            sd = statistics.stdev(est)
            lines.append(f"| {mode + 1} | {name} | {truth:g} | {(statistics.mean(est) - truth) / sd:+.2f} | {sd:.3g} "
                         f"| {statistics.median(se):.3g} ({statistics.median(se) / sd:.2f}×) | {100 * cover / m:.0f} % |")
    noise = [j["modes"][mode].get("noise_model", {}).get("F_s_N") for j in fits for mode in range(2)]
    if all(v is not None for v in noise):
        lines += ["", "noise model, F_s noise of modes 1, 2 (truth 2 N): median " +
                  " / ".join(f"{statistics.median(noise[mode::2]):.3g} N" for mode in range(2))]
    return "\n".join(lines)


def summarise(fits, replicates, duration, outlier_rate):
    m = len(fits)
    lines = [f"{m} logs of {duration:g} s, outlier rate {outlier_rate:g}, bootstrap {replicates} replicates each; "
             f"coverage Monte Carlo error ±{100 * math.sqrt(0.95 * 0.05 / m):.1f} points",
             "",
             "| mode | parameter | truth | mean error | empirical SD | median bootstrap SD | median HAC SE "
             "| coverage HAC CI | coverage reported bootstrap CI | coverage estimate ± 1.96 bootstrap SD |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for mode in range(2):
        for name in NAMES:
            truth = TRUTH[mode][name]
            est, boot_sd, hac_sd, cover_hac, cover_pct, cover_norm = [], [], [], 0, 0, 0
            for j in fits:
                if j.get("uncertainty", {}).get("std") == "bootstrap":
                    oe, boot = j["uncertainty"]["output_error"][mode], j["modes"][mode]
                else:  # before the fix: the bootstrap's in their own block
                    oe, boot = j["modes"][mode], j["bootstrap"]["modes"][mode]
                value = j["modes"][mode][name]
                est.append(value)
                boot_sd.append(boot["std"][name])
                hac_sd.append(oe["std"][name])
                cover_hac += oe["ci95"][name][0] <= truth <= oe["ci95"][name][1]
                cover_pct += boot["ci95"][name][0] <= truth <= boot["ci95"][name][1]
                cover_norm += abs(value - truth) <= Z95 * boot["std"][name]
            sd = statistics.stdev(est)
            lines.append(f"| {mode + 1} | {name} | {truth:g} | {100 * (statistics.mean(est) - truth) / truth:+.3f} % "
                         f"| {sd:.3g} | {statistics.median(boot_sd):.3g} ({statistics.median(boot_sd) / sd:.2f}×) "
                         f"| {statistics.median(hac_sd):.3g} ({statistics.median(hac_sd) / sd:.2f}×) "
                         f"| {100 * cover_hac / m:.0f} % | {100 * cover_pct / m:.0f} % | {100 * cover_norm / m:.0f} % |")
    accuracy = [a for j in fits for a in j["bootstrap"]["label_accuracy"]]
    lines.append("")
    lines.append(f"bootstrap replicates labelled correctly: median {100 * statistics.median(accuracy):.2f} %, "
                 f"lowest {100 * min(accuracy):.2f} %")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--logs", type=int, default=100, help="independent simulated logs M (default 100)")
    parser.add_argument("--bootstrap", type=int, default=20, help="bootstrap replicates per log (default 20)")
    parser.add_argument("--duration", type=float, default=15.0, help="log length in s (default 15)")
    parser.add_argument("--jobs", type=int, default=2, help="logs identified at once (default 2)")
    parser.add_argument("--first-seed", type=int, default=1001, help="seed of the first log (default 1001)")
    parser.add_argument("--outlier-rate", type=float, default=0.005,
                        help="fraction of F_s samples with a spike (default 0.005)")
    parser.add_argument("--out", help="directory for the JSON of each log (default: a temporary one)")
    parser.add_argument("--labeled", action="store_true",
                        help="keep the mode column: study the labeled fit's standard errors (no bootstrap)")
    parser.add_argument("--covariance", help="identify's --covariance (default: the binary's default)")
    args = parser.parse_args()
    if args.logs < 3 or args.bootstrap < 2 or args.jobs < 1 or not args.duration > 0:
        sys.exit("expected --logs >= 3, --bootstrap >= 2, --jobs >= 1 and --duration > 0")
    mjls = os.environ.get("MJLS", "build/release/apps/mjls")
    out = args.out or tempfile.mkdtemp(prefix="mjls_coverage_")
    os.makedirs(out, exist_ok=True)
    shutil.copyfile(PERSON, os.path.join(out, "person.yaml"))
    seeds = range(args.first_seed, args.first_seed + args.logs)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        done = list(pool.map(lambda s: run_one(mjls, out, s, args.duration, args.bootstrap, args.outlier_rate,
                                               args.labeled, args.covariance), seeds))
    failed = [seed for seed, j in done if j is None]
    fits = [j for _, j in done if j is not None]
    if failed:
        print(f"identification failed (exit != 0) on seeds {failed}; they are left out", file=sys.stderr)
    print(f"command: MJLS={mjls} {' '.join(sys.argv)}")
    if args.labeled:
        print(summarise_labeled(fits, args.duration, args.outlier_rate))
    else:
        print(summarise(fits, args.bootstrap, args.duration, args.outlier_rate))


if __name__ == "__main__":
    main()
