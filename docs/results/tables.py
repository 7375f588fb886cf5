"""The generated blocks of docs/ (see regenerate.py): one function per block NAME in GENERATORS,
each computed from the result CSVs committed beside this file, texts that interpret results
included."""
import csv
import io
import json
import math
import os
import re
import statistics
from contextlib import redirect_stdout

import yaml

import equivalence_table

HERE = os.path.dirname(os.path.abspath(__file__))

# Student's t 0.975 quantiles for 1..10 degrees of freedom (metrics/confidence.h has the same).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]

# The demo's thresholds (report/verdict.h).
COMPOSED_NOVEL_AND_COMPLETE = 0.25
MEMORIZED_COMPLETION = 0.80
MEMORIZED_NOVELTY = 0.05
GROUNDED_COMPLETION = 0.50


def rows_of(name):
    with open(os.path.join(HERE, name), newline="") as f:
        return [r for r in csv.DictReader(f) if r["state"] == "succeeded"]


def network(model, steps=None):
    """'{architecture: eqnet, eqnet: {..., fourier_features: 8}}' -> 'Eq-Net + Fourier'."""
    arch = re.search(r"architecture: (\w+)", model).group(1)
    name = {"eqnet": "Eq-Net", "unet": "U-Net", "dit": "DiT", "chi_unet": "Chi U-Net"}.get(arch, arch)
    if re.search(r"fourier_features: \d+", model):
        name += " + Fourier"
    return f"{name}, {int(steps):,} steps" if steps else name


def mean_interval(values):
    """'59.0 % ± 4.1' style parts: (mean, half width of the 95 % Student-t interval)."""
    m = statistics.mean(values)
    if len(values) < 2:
        return m, None
    half = T975[len(values) - 2] * statistics.stdev(values) / math.sqrt(len(values))
    return m, half


def fmt(value, rate, digits=1):
    """rate: True (a fraction, shown in percent), "count" (one decimal), or False (two)."""
    if rate == "count":
        return f"{value:.1f}".replace(".0", "") if float(value).is_integer() else f"{value:.1f}"
    return f"{100 * value:.{digits}f} %" if rate else f"{value:.{max(digits, 2)}f}"


def interval_text(values, rate, runs=True):
    """'59.0 % ± 4.1 %' (mean and 95 % half width), then the runs in brackets if `runs`."""
    m, half = mean_interval(values)
    text = fmt(m, rate) + (f" ± {fmt(half, rate)}" if half is not None else "")
    return text + (" (" + ", ".join(fmt(v, rate) for v in values) + ")" if runs else "")


def verdict_line(net, verdicts):
    """'- net: composed in 3 of 3 runs (...)' for a network's per-run verdicts."""
    counts = {name: verdicts.count(name) for name in dict.fromkeys(verdicts)}
    text = ", ".join(f"{name} in {n} of {len(verdicts)}" for name, n in counts.items())
    return f"- {net}: {text} runs (the demo's thresholds, `report/verdict.h`)."


def verdict(completion, novelty, both):
    if both >= COMPOSED_NOVEL_AND_COMPLETE:
        return "composed"
    if completion >= MEMORIZED_COMPLETION and novelty <= MEMORIZED_NOVELTY:
        return "memorized"
    if completion < GROUNDED_COMPLETION:
        return "not grounded"
    return "neither"


def by_trial(rows):
    """{trial: {stage: row}}"""
    out = {}
    for r in rows:
        out.setdefault(int(r["trial"]), {})[r["stage"]] = r
    return out


# ---- generators -------------------------------------------------------------------------------


def demo_calibration():
    rows = by_trial(rows_of("demo-calibration.csv"))
    lines = ["| trial | network, training steps | train steps/s (one thread) | sampler steps | "
             "completion | novelty | novel and complete | verdict |",
             "|---|---|---|---|---|---|---|---|"]
    for t, stages in sorted(rows.items()):
        train = stages["train"]
        net = network(train["train.model"], train["train.train.steps"])
        for stage, steps in (("sample100", 100), ("sample", 500)):
            s = stages[stage]
            c, n, b = (float(s[k]) for k in ("completion_rate", "novelty_rate",
                                              "novel_and_complete_rate"))
            lines.append(f"| {t} | {net} | {float(train['steps_per_second']):.1f} | {steps} | "
                         f"{fmt(c, True)} | {fmt(n, True)} | {fmt(b, True)} | "
                         f"{verdict(c, n, b)} |")
    return "\n".join(lines)


def demo_run_files(prefix):
    """(csv, log, seed) of the runs `PREFIX-seedN` present, N = 0, 1, 2."""
    return [(f"{prefix}-seed{n}.csv", f"{prefix}-seed{n}.log", n) for n in range(3)
            if os.path.exists(os.path.join(HERE, f"{prefix}-seed{n}.csv"))]


DEMO_VALUES = [("sample", "completion_rate", "completion", True),
               ("sample", "novelty_rate", "novelty", True),
               ("sample", "novel_and_complete_rate", "novel and complete", True),
               ("sample", "unique_novel_and_complete", "distinct novel complete paths", "count"),
               ("analyze", "equivariance_error", "shift-equivariance error", False),
               ("analyze", "locality_integral", "`locality_integral`", False),
               ("train", "steps_per_second", "train steps/s (one thread)", "count"),
               ("train", "wall_seconds", "train job minutes", "count")]
TIMING_KEYS = ("steps_per_second", "wall_seconds")


def demo_runs(prefix="demo", show_wall=True):
    """The demo's runs PREFIX-seedN: per network, mean ± 95 % over the runs and each run's value;
    its verdict per run; and, with `show_wall`, the wall times the runs printed."""
    present = demo_run_files(prefix)
    if not present:
        return f"No runs `docs/results/{prefix}-seedN.csv` are committed yet."
    per_net = {}  # network -> value -> [per seed]
    walls = []
    for csv_name, log_name, seed in present:
        for _, stages in sorted(by_trial(rows_of(csv_name)).items()):
            net = network(stages["train"]["train.model"], stages["train"]["train.train.steps"])
            for stage, key, _, _ in DEMO_VALUES:
                value = float(stages[stage][key])
                per_net.setdefault(net, {}).setdefault(key, []).append(
                    value / 60 if key == "wall_seconds" else value)
        with open(os.path.join(HERE, log_name)) as f:
            log = f.read()
        # absl's duration format: "8m31s", "11m", "1h2m3s".
        m = re.search(r"wall time (?:(\d+)h)?(?:(\d+)m)?(?:(\d+)s)?;", log)
        seconds = int(m.group(1) or 0) * 3600 + int(m.group(2) or 0) * 60 + int(m.group(3) or 0)
        # A run that did not have the machine to itself says so in its log's first line.
        walls.append((seconds, log.startswith("# shared")))
    seeds = ", ".join(str(s) for _, _, s in present)
    nets = list(per_net)
    lines = ["| | " + " | ".join(f"{n}: mean ± 95 % (seeds {seeds})" for n in nets) + " |",
             "|---" * (len(nets) + 1) + "|"]
    for _, key, title, rate in DEMO_VALUES:
        if key in TIMING_KEYS and not show_wall:
            continue
        cells = []
        for n in nets:
            cells.append(interval_text(per_net[n][key], rate))
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    wall_text = ", ".join(f"{w // 60} min {w % 60:02d} s" + (" (shared the cores)" if shared else "")
                          for w, shared in walls)
    alone = [w for w, shared in walls if not shared]
    if show_wall:
        lines.append(f"| demo wall time, 2 cores | {wall_text} (seeds {seeds}) |" +
                     " |" * (len(nets) - 1))
    # The reading, from the same numbers: each network's verdict per seed.
    verdicts = {}
    for n in nets:
        v = per_net[n]
        verdicts[n] = [verdict(c, nov, b) for c, nov, b in zip(
            v["completion_rate"], v["novelty_rate"], v["novel_and_complete_rate"])]
    lines.append("")
    for n in nets:
        lines.append(f"- {n}: {', '.join(verdicts[n])} (seeds {seeds}).")
    contrast = [all(verdicts[a][i] == "composed" and verdicts[b][i] == "memorized"
                    for a, b in [(nets[0], nets[1])]) for i in range(len(present))]
    held = sum(contrast)
    timing = (f"; the slowest run that had the machine to itself took {max(alone) // 60} min "
              f"{max(alone) % 60:02d} s{' (over the 10-minute budget)' if max(alone) > 600 else ''}"
              if show_wall and alone else "")
    lines.append(f"- The contrast (the first composing while the second memorizes) appeared in "
                 f"{held} of {len(present)} runs{timing}.")
    return "\n".join(lines)


# The rows of a sample job's outcomes that the held-out and replanning tables share.
OUTCOME_VALUES = [("sample", "success_rate", "success", True),
                  ("sample", "completion_rate", "completion", True),
                  ("sample", "novelty_rate", "novelty", True),
                  ("sample", "novel_and_complete_rate", "novel and complete", True),
                  ("sample", "unique_novel_and_complete", "distinct novel complete paths", "count")]

HELDOUT_VALUES = OUTCOME_VALUES + [
    ("analyze", "equivariance_error", "shift-equivariance error", False),
    ("analyze", "locality_integral", "`locality_integral`", False),
    # Rates, not wall times: a job resumed from a checkpoint ran only part of its steps.
    ("train", "steps_per_second", "train steps/s (one thread, beside another job)", "count")]


def demo_calibration_seeds():
    """Collect seed 0, training seeds 0-2: the U-Net of demo-calibration-seeds.csv and the fast
    path's Fourier Eq-Net of fast-path-equivalence.csv, 500 DDPM steps."""
    rows = []
    for _, stages in sorted(by_trial(rows_of("fast-path-equivalence.csv")).items()):
        train = stages.get("train", {})
        if "fourier_features" in train.get("train.model", "") and \
                stages["sample"]["train.model.kernels"] == "fast":
            rows.append((network(train["train.model"], train["train.train.steps"]),
                         int(stages["sample"]["train.train.seed"]), train, stages["sample"]))
    # Its model and steps are the file's, not swept: read them from its stored spec.
    with open(os.path.join(HERE, "demo-calibration-seeds.sweep.yaml")) as f:
        stage = yaml.safe_load(f)["stages"]["train"]
    fixed = {"train.model": json.dumps(stage["model"]).replace('"', ""),
             "train.train.steps": stage["train"]["steps"]}
    for _, stages in sorted(by_trial(rows_of("demo-calibration-seeds.csv")).items()):
        if "sample" not in stages:
            continue
        train = {**fixed, **stages["train"]}
        rows.append((network(train["train.model"], train["train.train.steps"]),
                     int(stages["sample"]["train.train.seed"]), train, stages["sample"]))
    lines = ["| network, training steps | training seed | completion | novelty | "
             "novel and complete | verdict | source |", "|---|---|---|---|---|---|---|"]
    for net, seed, train, sample in rows:
        c, n, b = (float(sample[k]) for k in ("completion_rate", "novelty_rate",
                                               "novel_and_complete_rate"))
        source = ("`fast-path-equivalence.csv`" if "train.model.kernels" in sample
                  else "`demo-calibration-seeds.csv`")
        lines.append(f"| {net} | {seed} | {fmt(c, True)} | {fmt(n, True)} | {fmt(b, True)} | "
                     f"{verdict(c, n, b)} | {source} |")
    return "\n".join(lines)


def fourier_heldout():
    """Per network and held-out dataset (collect seed): mean ± 95 % over training seeds, and
    over all of that network's runs; then each network's verdict per run."""
    if not os.path.exists(os.path.join(HERE, "fourier-features-heldout.csv")):
        return "No run `docs/results/fourier-features-heldout.csv` is committed yet."
    data = {}  # network -> collect seed -> value -> {train seed: value}
    for _, stages in sorted(by_trial(rows_of("fourier-features-heldout.csv")).items()):
        if not all(stage in stages for stage in ("train", "sample", "analyze")):
            continue
        train = stages["train"]
        net = network(train["train.model"])
        collect_seed = int(stages["sample"]["collect.seed"])
        train_seed = int(stages["sample"]["train.train.seed"])
        for stage, key, _, _ in HELDOUT_VALUES:
            value = float(stages[stage][key])
            data.setdefault(net, {}).setdefault(collect_seed, {}).setdefault(key, {})[
                train_seed] = value / 60 if key == "wall_seconds" else value
    columns = [(net, seed) for net in data for seed in sorted(data[net])] + \
              [(net, None) for net in data]
    header = []
    for net, seed in columns:
        if seed is None:
            header.append(f"{net}: all runs")
        else:
            seeds = ", ".join(str(s) for s in sorted(data[net][seed]["completion_rate"]))
            header.append(f"{net}: collect seed {seed} (training seeds {seeds})")
    lines = ["| | " + " | ".join(header) + " |", "|---" * (len(columns) + 1) + "|"]
    for _, key, title, rate in HELDOUT_VALUES:
        cells = []
        for net, seed in columns:
            runs = [data[net][seed]] if seed is not None else \
                [data[net][s] for s in sorted(data[net])]
            values = [v for run in runs for _, v in sorted(run[key].items())]
            cells.append(interval_text(values, rate) if seed is not None else
                         interval_text(values, rate, runs=False) + f" (n = {len(values)})")
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    lines.append("")
    for net in data:
        verdicts = []
        for seed in sorted(data[net]):
            v = data[net][seed]
            for t in sorted(v["completion_rate"]):
                verdicts.append(verdict(v["completion_rate"][t], v["novelty_rate"][t],
                                        v["novel_and_complete_rate"][t]))
        lines.append(verdict_line(net, verdicts))
    return "\n".join(lines)


EARLY_STOPPING_VALUES = [("completion_rate", "completion"), ("novelty_rate", "novelty"),
                         ("novel_and_complete_rate", "novel and complete")]


def early_stopping():
    """Per network and snapshot step: mean ± 95 % over training seeds of the sampled rates; then,
    per network, where its novel-and-complete peaks and what is left of it at the last step."""
    if not os.path.exists(os.path.join(HERE, "early-stopping.csv")):
        return "No run `docs/results/early-stopping.csv` is committed yet."
    data = {}  # network -> step -> key -> {train seed: value}
    for _, stages in sorted(by_trial(rows_of("early-stopping.csv")).items()):
        if "sample" not in stages or "train" not in stages:
            continue
        sample = stages["sample"]
        net = network(stages["train"]["train.model"])
        step = int(sample["sample.checkpoint_step"])
        assert int(float(sample["trained_steps"])) == step, "a sample of the wrong snapshot"
        for key, _ in EARLY_STOPPING_VALUES:
            data.setdefault(net, {}).setdefault(step, {}).setdefault(key, {})[
                int(sample["train.train.seed"])] = float(sample[key])
    if not data:
        return "No run `docs/results/early-stopping.csv` is committed yet."
    nets = list(data)
    header = ["training steps"] + [f"{net}: {title}" for net in nets
                                   for _, title in EARLY_STOPPING_VALUES]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    steps = sorted({step for net in nets for step in data[net]})
    for step in steps:
        cells = [f"{step:,}"]
        for net in nets:
            for key, _ in EARLY_STOPPING_VALUES:
                values = list(data[net].get(step, {}).get(key, {}).values())
                if not values:
                    cells.append("")
                    continue
                cells.append(interval_text(values, True, runs=False) +
                             (f" (n = {len(values)})" if len(values) < 3 else ""))
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    for net in nets:
        def mean_at(step, key):
            return statistics.mean(data[net][step][key].values())
        done = sorted(data[net])
        peak = max(done, key=lambda step: mean_at(step, "novel_and_complete_rate"))
        last = done[-1]
        first = done[0]
        peak_value = mean_at(peak, "novel_and_complete_rate")
        last_value = mean_at(last, "novel_and_complete_rate")
        kept = f"{100 * last_value / peak_value:.0f} % of it" if peak_value > 0 else "nothing"
        lines.append(
            f"- {net}: novel and complete peaks at {peak:,} steps ({fmt(peak_value, True)}); at "
            f"{last:,} steps it is {fmt(last_value, True)}, {kept}. Novelty goes from "
            f"{fmt(mean_at(first, 'novelty_rate'), True)} at {first:,} steps to "
            f"{fmt(mean_at(last, 'novelty_rate'), True)}, completion from "
            f"{fmt(mean_at(first, 'completion_rate'), True)} to "
            f"{fmt(mean_at(last, 'completion_rate'), True)}; verdict at {last:,} steps: "
            f"{verdict(mean_at(last, 'completion_rate'), mean_at(last, 'novelty_rate'), last_value)}.")
        # The effect: an earlier peak whose 95 % interval lies above the last step's mean.
        _, peak_half = mean_interval(list(data[net][peak]["novel_and_complete_rate"].values()))
        shows = peak < last and last_value < peak_value - (peak_half or 0)
        lines.append(
            f"  The paper's early-stopping effect (novel and complete higher before the last step, "
            f"beyond the peak's 95 % interval) {'shows' if shows else 'does not show'} over these "
            f"steps.")
    # The same training seeds on the same dataset without snapshots: the final snapshot must
    # sample what the run without them sampled (snapshots change no weight).
    heldout = os.path.join(HERE, "fourier-features-heldout.csv")
    if os.path.exists(heldout):
        finals = {}
        for _, stages in by_trial(rows_of("fourier-features-heldout.csv")).items():
            sample = stages.get("sample")
            if sample and network(sample["train.model"]) == "Eq-Net + Fourier" and \
                    sample["collect.seed"] == "1":
                finals[int(sample["train.train.seed"])] = float(sample["novel_and_complete_rate"])
        net = next((n for n in nets if "Fourier" in n), None)
        last = max(data[net]) if net else None
        ours = data[net][last]["novel_and_complete_rate"] if net else {}
        same = [t for t in sorted(ours) if t in finals and finals[t] == ours[t]]
        if ours and finals:
            lines.append(
                f"- Check: at {last:,} steps the {net}'s novel and complete equals, seed for seed, "
                f"that of `fourier-features-heldout.yaml`'s collect seed 1 runs, trained without "
                f"snapshots, in {len(same)} of {len(ours)} training seeds.")
    return "\n".join(lines)


GC_VALUES = [("success_rate", "success (reached the goal alive)", True),
             ("unique_successful_paths_per_pair",
              "distinct successful paths per pair (the paper's count)", "count"),
             ("unique_successful_outcomes", "distinct successful paths over all pairs", "count"),
             ("novelty_rate", "novel", True),
             ("evaluation_pairs", "evaluation pairs", "count"),
             ("rollouts_per_pair", "rollouts per pair", "count"),
             ("samples", "plans", "count"),
             ("locality_integral", "`locality_integral`", False)]


def maze_gc_per_pair():
    """Maze-GC with 500 rollouts per evaluation pair: mean ± 95 % over training seeds, each
    seed's value in brackets, beside the paper's Eq-Net."""
    if not os.path.exists(os.path.join(HERE, "maze-gc-per-pair.csv")):
        return "No run `docs/results/maze-gc-per-pair.csv` is committed yet."
    per_seed = {}  # training seed -> the sample row, with the analyze row's values merged in
    for _, stages in sorted(by_trial(rows_of("maze-gc-per-pair.csv")).items()):
        if "sample" in stages and "analyze" in stages:
            per_seed[int(stages["sample"]["train.train.seed"])] = {
                **stages["sample"], **{k: v for k, v in stages["analyze"].items() if v != ""}}
    if not per_seed:
        return "No sample job of `docs/results/maze-gc-per-pair.csv` has finished yet."
    seeds = sorted(per_seed)
    paper = {"success_rate": "83.8 % ± 6.4", "unique_successful_paths_per_pair": "116.8 ± 4.8"}
    lines = [f"| | Eq-Net + Fourier, collect seed 1 (training seeds "
             f"{', '.join(map(str, seeds))}) | paper's Eq-Net (its Table *gc_results*) |",
             "|---|---|---|"]
    for key, title, rate in GC_VALUES:
        values = [float(per_seed[t][key]) for t in seeds]
        lines.append(f"| {title} | {interval_text(values, rate)} | {paper.get(key, '')} |")
    return "\n".join(lines)


REPLANNING_VALUES = OUTCOME_VALUES + [
    ("sample", "plans_per_rollout", "plans per executed rollout", "count"),
    ("analyze", "rf_first_window", "receptive-field window, first step (states)", "count"),
    ("analyze", "equivariance_error", "shift-equivariance error", False)]


def replanning():
    """Per planner: mean ± 95 % over training seeds, the runs in brackets; then the comparison
    the paper's Figure "replanning" makes, read from the numbers."""
    if not os.path.exists(os.path.join(HERE, "replanning.csv")):
        return "No run `docs/results/replanning.csv` is committed yet."
    data = {}  # planner -> value -> [runs in training-seed order]
    spans = {}  # planner -> control steps one plan spans
    for _, stages in sorted(by_trial(rows_of("replanning.csv")).items()):
        if not all(stage in stages for stage in ("train", "sample", "analyze")):
            continue
        sample = stages["sample"]
        net = network(stages["train"]["train.model"])
        ta = int(float(sample.get("sample.execution_horizon") or 0))
        chunks = int(float(sample.get("sample.chunks") or 0))
        horizon = int(sample["train.train.horizon"])
        skip = int(sample.get("train.train.skip") or 8)
        if ta > 0:
            net = f"Diffusion Policy ({net}, Ta {ta})"
            spans[net] = ta * skip
        elif chunks > 0:
            overlap = int(re.search(r"neighbour_overlap: (\d+)", sample["train.model"]).group(1))
            net = f"CompDiffuser ({net}, {chunks} × {horizon})"
            spans[net] = (chunks * horizon - (chunks - 1) * overlap - 1) * skip
        else:
            spans[net] = (horizon - 1) * skip
        for stage, key, _, _ in REPLANNING_VALUES:
            raw = stages[stage].get(key, "")
            value = float(raw) if raw != "" else 1.0  # open loop: one plan per rollout
            data.setdefault(net, {}).setdefault(key, []).append(value)
    nets = list(data)
    lines = ["| | " + " | ".join(f"{n} (n = {len(data[n]['completion_rate'])})" for n in nets) +
             " |", "|---" * (len(nets) + 1) + "|"]
    for _, key, title, rate in REPLANNING_VALUES:
        lines.append(f"| {title} | " +
                     " | ".join(interval_text(data[net][key], rate) for net in nets) + " |")
    lines.append("| control steps one plan spans | " +
                 " | ".join(str(spans[n]) for n in nets) + " |")
    lines.append("")
    both = {n: mean_interval(data[n]["novel_and_complete_rate"]) for n in nets}
    ranked = sorted(nets, key=lambda n: -both[n][0])
    lines.append("Ranked by novel and complete: " + ", ".join(
        f"{n} {fmt(both[n][0], True)}" for n in ranked) + ".")
    for net in nets:
        lines.append(verdict_line(net, [verdict(c, v, b) for c, v, b in zip(
            data[net]["completion_rate"], data[net]["novelty_rate"],
            data[net]["novel_and_complete_rate"])]))
    eqnet = [n for n in nets if n.startswith("Eq-Net")]
    chunked = [n for n in nets if n.startswith(("Diffusion Policy", "CompDiffuser"))]
    lines.append("")
    for net in chunked:
        completion = statistics.mean(data[net]["completion_rate"])
        if completion < GROUNDED_COMPLETION:
            lines.append(
                f"- {net} completes {fmt(completion, True)} of its plans on average, below the "
                f"{fmt(GROUNDED_COMPLETION, True)} at which a planner counts as grounded: at this "
                "budget its novelty does not measure composition.")
        elif eqnet:
            (pm, ph), (em, eh) = both[net], both[eqnet[0]]
            apart = ph is not None and eh is not None and (pm - ph > em + eh or em - eh > pm + ph)
            lines.append(
                f"- {net}'s novel-and-complete rate is {100 * abs(pm - em):.1f} points "
                f"{'above' if pm > em else 'below'} the Eq-Net's; their 95 % intervals "
                f"{'do not overlap' if apart else 'overlap'}.")
    return "\n".join(lines)


def fast_path_equivalence():
    out = io.StringIO()
    with redirect_stdout(out):
        equivalence_table.main(os.path.join(HERE, "fast-path-equivalence.csv"))
    return out.getvalue().strip()


GROUNDING_TARGET_COMPLETION = 0.90  # issue 25 §3
GROUNDING_TARGET_NOVEL_AND_COMPLETE = 0.50


def grounding_config(model, horizon, skip):
    """'{architecture: eqnet, eqnet: {channels: 128, depth: 6}}' -> '128 ch, 6 blocks, KER 4, ...'."""
    def field(name, default):
        m = re.search(name + r": (\d+)", model)
        return int(m.group(1)) if m else default
    return (f"{field('channels', 64)} ch, {field('depth', 6)} hidden blocks, "
            f"KER {field('kernel_expansion_rate', 4)}, horizon {horizon} at skip {skip}")


def eqnet_grounding():
    """Per configuration and sampled snapshot: the rates of the one calibration run (collect and
    training seed 0); then which configurations meet the grounding target, and which have not
    been sampled yet."""
    name = "eqnet-grounding.csv"
    if not os.path.exists(os.path.join(HERE, name)):
        return "No run `docs/results/eqnet-grounding.csv` is committed yet."
    with open(os.path.join(HERE, name), newline="") as f:
        everything = list(csv.DictReader(f))
    configs = {}  # config -> {step: sample row}
    for r in everything:
        if r["stage"] != "collect":
            continue
        config = grounding_config(r["train.model"], r["train.train.horizon"], r["train.train.skip"])
        configs.setdefault(config, {})
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        if "sample" not in stages:
            continue
        sample = stages["sample"]
        config = grounding_config(sample["train.model"], sample["train.train.horizon"],
                                  sample["train.train.skip"])
        step = int(sample["sample.checkpoint_step"])
        assert int(float(sample["trained_steps"])) == step, "a sample of the wrong snapshot"
        configs[config][step] = sample
    header = ["configuration", "training steps", "success", "completion", "novelty",
              "novel and complete", "distinct novel complete paths"]
    lines = ["| " + " | ".join(header) + " |", "|---" * len(header) + "|"]
    for config, steps in configs.items():
        for step in sorted(steps):
            r = steps[step]
            lines.append(f"| {config} | {step:,} | {fmt(float(r['success_rate']), True)} | "
                         f"{fmt(float(r['completion_rate']), True)} | "
                         f"{fmt(float(r['novelty_rate']), True)} | "
                         f"{fmt(float(r['novel_and_complete_rate']), True)} | "
                         f"{int(float(r['unique_novel_and_complete']))} |")
    lines.append("")
    for config, steps in configs.items():
        if not steps:
            lines.append(f"- {config}: no snapshot sampled yet (its train job is still running).")
            continue
        best = max(steps, key=lambda step: float(steps[step]["novel_and_complete_rate"]))
        completion = float(steps[best]["completion_rate"])
        both = float(steps[best]["novel_and_complete_rate"])
        meets = (completion >= GROUNDING_TARGET_COMPLETION and
                 both >= GROUNDING_TARGET_NOVEL_AND_COMPLETE)
        lines.append(
            f"- {config}: best at {best:,} steps, {fmt(completion, True)} completion and "
            f"{fmt(both, True)} novel and complete: "
            f"{'meets' if meets else 'short of'} the target "
            f"(≥ {fmt(GROUNDING_TARGET_COMPLETION, True, 0)} and "
            f"≥ {fmt(GROUNDING_TARGET_NOVEL_AND_COMPLETE, True, 0)}); verdict "
            f"{verdict(completion, float(steps[best]['novelty_rate']), both)}.")
    return "\n".join(lines)


GENERATORS = {
    "demo-calibration": demo_calibration,
    "demo-calibration-seeds": demo_calibration_seeds,
    "demo-runs": demo_runs,
    "demo-v1-runs": lambda: demo_runs("demo-v1", show_wall=False),
    "early-stopping": early_stopping,
    "eqnet-grounding": eqnet_grounding,
    "fast-path-equivalence": fast_path_equivalence,
    "fourier-heldout": fourier_heldout,
    "maze-gc-per-pair": maze_gc_per_pair,
    "replanning": replanning,
}
