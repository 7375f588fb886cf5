#!/usr/bin/env python3
"""The fast path against the reference path, from a `stitchlab results --format csv` table of
docs/sweeps/fast-path-equivalence.yaml: per network and result value, each path's mean over its
training seeds (± its standard deviation), and whether the fast path's mean lies within the
reference path's seed-to-seed spread: |fast − reference| ≤ 2 standard deviations of the
reference's seeds and, for rates, ≤ 10 points. Given a second table of the fast path on the
same demonstrations, settings and seeds, the same comparison for its networks against the first
table's reference path: docs/sweeps/fast-path-bf16.yaml (under BF16 compute), or
docs/sweeps/fast-path-unet.yaml (the time-major U-Net, in float32 and under BF16 compute: the
third argument, `fast` or `bf16`, picks which rows by their train.train.bf16).

    python3 docs/results/equivalence_table.py docs/results/fast-path-equivalence.csv
    python3 docs/results/equivalence_table.py docs/results/fast-path-equivalence.csv \
        docs/results/fast-path-bf16.csv
    python3 docs/results/equivalence_table.py docs/results/fast-path-equivalence.csv \
        docs/results/fast-path-unet.csv fast
"""
import csv
import re
import statistics
import sys

from table_helpers import with_stage_values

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


def load(path, label=None):
    """{(network, path): {value: {seed: value}}}, with the train jobs' steps_per_second and
    wall_seconds beside the result values; the path is the row's train.model.kernels, or given
    `label`, `bf16` or `fast` by the row's train.train.bf16 where the table varies it, `label`
    for every row where it does not."""
    rows = {}
    extra = [("train", "steps_per_second", "", False), ("train", "wall_seconds", "", False)]
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["state"] != "succeeded":
                continue
            row = with_stage_values(path, row, ("train.model",))  # a sweep of one network
            if label is None:
                path_of_row = row["train.model.kernels"]
            elif "train.train.bf16" in row:
                path_of_row = "bf16" if row["train.train.bf16"] == "true" else "fast"
            else:
                path_of_row = label
            key = (network(row["train.model"]), path_of_row)
            for stage, value, _, _ in VALUES + extra:
                if row["stage"] == stage and row.get(value, "") != "":
                    seed = int(row["train.train.seed"])
                    rows.setdefault(key, {}).setdefault(value, {})[seed] = float(row[value])
    return rows


def by_seed(values):
    return [values[s] for s in sorted(values)]


def cell(values, rate):
    scale = 100 if rate else 1
    mean = statistics.mean(values) * scale
    sd = statistics.stdev(values) * scale if len(values) > 1 else 0.0
    digits = 1 if rate else 2
    return mean, sd, f"{mean:.{digits}f} ± {sd:.{digits}f} (n={len(values)})"


TITLES = {"fast": "fast", "bf16": "fast + BF16"}


def main(path, second_path=None, candidate=None):
    data = load(path)
    order = data
    if second_path:
        candidate = candidate or "bf16"
        order = load(second_path, label=candidate)
        data.update(order)
    else:
        candidate = "fast"
    name = TITLES[candidate]
    networks = sorted({n for n, p in order if p == candidate},
                      key=lambda n: list(order).index((n, candidate)))
    print(f"| network | value | reference: mean ± sd over seeds | {name}: mean ± sd | "
          f"{name} − reference | within the reference's spread |")
    print("|---|---|---|---|---|---|")
    held, checked = 0, 0
    for net in networks:
        fast, ref = data.get((net, candidate), {}), data.get((net, "reference"), {})
        for _, value, title, rate in VALUES:
            if value not in fast or value not in ref:
                continue
            f_mean, _, f_text = cell(by_seed(fast[value]), rate)
            r_mean, r_sd, r_text = cell(by_seed(ref[value]), rate)
            diff = f_mean - r_mean
            ok = abs(diff) <= 2 * r_sd + 1e-9 and (not rate or abs(diff) <= 10)
            held += ok
            checked += 1
            unit = " points" if rate else ""
            print(f"| {net} | {title} | {r_text} | {f_text} | {diff:+.{1 if rate else 2}f}{unit} "
                  f"| {'yes' if ok else '**no**'} (2 sd = {2 * r_sd:.{1 if rate else 2}f}) |")
    print(f"\n{held} of {checked} comparisons within the reference path's spread.\n")
    # Per seed: do the two paths' runs from the same seed give the same table values (to the
    # CSV's four decimals)? And what did a train job cost on each path (one-thread workers,
    # side by side)? Not for a second table: it ran on another day, maybe another machine.
    if second_path:
        return
    print(f"| network | seeds with equal values on both paths | train steps/s, reference → "
          f"{name} (median) | train job minutes, reference → {name} (median) |")
    print("|---|---|---|---|")
    for net in networks:
        fast, ref = data.get((net, candidate), {}), data.get((net, "reference"), {})
        seeds = sorted(set.intersection(*[set(fast.get(v, {})) & set(ref.get(v, {}))
                                          for _, v, _, _ in VALUES]))
        equal = sum(all(round(fast[v][s], 4) == round(ref[v][s], 4) for _, v, _, _ in VALUES)
                    for s in seeds)
        rate = [statistics.median(by_seed(p.get("steps_per_second", {0: 0}))) for p in (ref, fast)]
        wall = [statistics.median(by_seed(p.get("wall_seconds", {0: 0}))) / 60 for p in (ref, fast)]
        print(f"| {net} | {equal} of {len(seeds)} | {rate[0]:.1f} → {rate[1]:.1f} "
              f"({rate[1] / rate[0]:.2f}×) | {wall[0]:.1f} → {wall[1]:.1f} |")


if __name__ == "__main__":
    main(*sys.argv[1:4])
