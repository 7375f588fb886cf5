#!/usr/bin/env python3
"""The fast path against the reference path, from a `stitchlab results --format csv` table of
docs/sweeps/fast-path-equivalence.yaml: per network and result value, each path's mean over its
training seeds (± its standard deviation), and whether the fast path's mean lies within the
reference path's seed-to-seed spread: |fast − reference| ≤ 2 standard deviations of the
reference's seeds and, for rates, ≤ 10 points.

    python3 docs/results/equivalence_table.py docs/results/fast-path-equivalence.csv
"""
import csv
import re
import statistics
import sys

# (stage, result value, column title, a rate in percent)
VALUES = [
    ("sample", "completion_rate", "completion", True),
    ("sample", "novelty_rate", "novelty", True),
    ("sample", "novel_and_complete_rate", "novel and complete", True),
    ("analyze", "locality_integral", "locality_integral", False),
    ("analyze", "equivariance_error", "equivariance error", False),
]


def network(model):
    """'{architecture: eqnet, eqnet: {..., fourier_features: 8}}' -> 'eqnet, Fourier K=8'."""
    arch = re.search(r"architecture: (\w+)", model).group(1)
    fourier = re.search(r"fourier_features: (\d+)", model)
    return arch + (f" + Fourier K={fourier.group(1)}" if fourier else "")


def load(path):
    """{(network, kernels): {value: [one per seed]}}, seeds in ascending order."""
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["state"] != "succeeded":
                continue
            key = (network(row["train.model"]), row["train.model.kernels"])
            for stage, value, _, _ in VALUES:
                if row["stage"] == stage and row.get(value, "") != "":
                    seed = int(row["train.train.seed"])
                    rows.setdefault(key, {}).setdefault(value, {})[seed] = float(row[value])
    return {k: {v: [s[i] for i in sorted(s)] for v, s in values.items()}
            for k, values in rows.items()}


def cell(values, rate):
    scale = 100 if rate else 1
    mean = statistics.mean(values) * scale
    sd = statistics.stdev(values) * scale if len(values) > 1 else 0.0
    digits = 1 if rate else 2
    return mean, sd, f"{mean:.{digits}f} ± {sd:.{digits}f} (n={len(values)})"


def main(path):
    data = load(path)
    networks = sorted({n for n, _ in data}, key=lambda n: list(data).index((n, "fast")))
    print("| network | value | reference: mean ± sd over seeds | fast: mean ± sd | "
          "fast − reference | within the reference's spread |")
    print("|---|---|---|---|---|---|")
    held, checked = 0, 0
    for net in networks:
        fast, ref = data.get((net, "fast"), {}), data.get((net, "reference"), {})
        for _, value, title, rate in VALUES:
            if value not in fast or value not in ref:
                continue
            f_mean, _, f_text = cell(fast[value], rate)
            r_mean, r_sd, r_text = cell(ref[value], rate)
            diff = f_mean - r_mean
            ok = abs(diff) <= 2 * r_sd + 1e-9 and (not rate or abs(diff) <= 10)
            held += ok
            checked += 1
            unit = " points" if rate else ""
            print(f"| {net} | {title} | {r_text} | {f_text} | {diff:+.{1 if rate else 2}f}{unit} "
                  f"| {'yes' if ok else '**no**'} (2 sd = {2 * r_sd:.{1 if rate else 2}f}) |")
    print(f"\n{held} of {checked} comparisons within the reference path's spread.")


if __name__ == "__main__":
    main(sys.argv[1])
