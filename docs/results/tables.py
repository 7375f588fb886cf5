"""The generated blocks of docs/ (see regenerate.py): one function per block NAME in GENERATORS,
each computed from the result CSVs committed beside this file, texts that interpret results
included. Shared helpers: table_helpers.py; some generators have modules of their own."""
import io
import os
import re
import statistics
from contextlib import redirect_stdout

import equivalence_table
from compdiffuser_table import (compdiffuser_backbone, compdiffuser_calibration,
                                compdiffuser_schedule)
from conventions_table import conventions
from grounding_table import eqnet_grounding
from replanning_table import replanning, replanning_calibration
from robustness_table import fourier_robustness
from sample_sweep_table import sample_sweep_table
from seeds_table import ARCHITECTURE_VALUES, GROUNDING_TARGETS, seeds_table
from table_helpers import (HERE, by_trial, fmt, interval_text, mean_interval, network, rates,
                           rows_of, verdict, with_stage_values)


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
            c, n, b = rates(s)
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
    for _, stages in sorted(by_trial(rows_of("demo-calibration-seeds.csv")).items()):
        if "sample" not in stages:
            continue
        # Its model and steps are the file's, not swept: from its stored spec.
        train = with_stage_values("demo-calibration-seeds.csv", stages["train"],
                                  ("train.model", "train.train.steps"))
        rows.append((network(train["train.model"], train["train.train.steps"]),
                     int(stages["sample"]["train.train.seed"]), train, stages["sample"]))
    lines = ["| network, training steps | training seed | completion | novelty | "
             "novel and complete | verdict | source |", "|---|---|---|---|---|---|---|"]
    for net, seed, train, sample in rows:
        c, n, b = rates(sample)
        source = ("`fast-path-equivalence.csv`" if "train.model.kernels" in sample
                  else "`demo-calibration-seeds.csv`")
        lines.append(f"| {net} | {seed} | {fmt(c, True)} | {fmt(n, True)} | {fmt(b, True)} | "
                     f"{verdict(c, n, b)} | {source} |")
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


def equivalence(*args):
    """equivalence_table.py's output for `args`: CSV file names beside this script, then which
    rows of the second (`fast` or `bf16`) where it holds both."""
    for name in args:
        if name.endswith(".csv") and not os.path.exists(os.path.join(HERE, name)):
            return f"No run `docs/results/{name}` is committed yet."
    out = io.StringIO()
    with redirect_stdout(out):
        equivalence_table.main(
            *[os.path.join(HERE, a) if a.endswith(".csv") else a for a in args])
    return out.getvalue().strip()


GENERATORS = {
    "compdiffuser-backbone": compdiffuser_backbone,
    "compdiffuser-calibration": compdiffuser_calibration,
    "compdiffuser-schedule": compdiffuser_schedule,
    "conventions": conventions,
    "demo-calibration": demo_calibration,
    "demo-calibration-seeds": demo_calibration_seeds,
    "demo-runs": demo_runs,
    "demo-v1-runs": lambda: demo_runs("demo-v1", show_wall=False),
    "early-stopping": early_stopping,
    "eqnet-grounding": eqnet_grounding,
    "eqnet-grounding-long": lambda: eqnet_grounding("eqnet-grounding-long.csv"),
    # BF16 compute (fast-path-bf16.csv), and the time-major U-Net in float32 and under BF16
    # (fast-path-unet.csv), against fast-path-equivalence.csv's reference path.
    "fast-path-bf16": lambda: equivalence("fast-path-equivalence.csv", "fast-path-bf16.csv"),
    "fast-path-chi-unet": lambda: equivalence("fast-path-chi-unet.csv"),
    "fast-path-dit": lambda: equivalence("fast-path-dit.csv"),
    "fast-path-equivalence": lambda: equivalence("fast-path-equivalence.csv"),
    "fast-path-unet": lambda: equivalence("fast-path-equivalence.csv", "fast-path-unet.csv",
                                          "fast"),
    "fast-path-unet-bf16": lambda: equivalence("fast-path-equivalence.csv",
                                               "fast-path-unet.csv", "bf16"),
    "arch-compare-maze": lambda: seeds_table("arch-compare-maze.csv", ARCHITECTURE_VALUES),
    "arch-compare-maze-heldout": lambda: seeds_table("arch-compare-maze-heldout.csv",
                                                     ARCHITECTURE_VALUES),
    # The paper's Figure comp_strategies: distinct novel successful paths (the equality rule),
    # Eq-Net 62 > Eq-Net+PosEnc 38 > U-Net+Aug 11 > U-Net 0.
    "locality-vs-equivariance": lambda: seeds_table(
        "locality-vs-equivariance.csv", ARCHITECTURE_VALUES,
        ranking=("unique_successful_novel_by_equality", "novel successful paths (equality rule)",
                 ("Eq-Net", "Eq-Net + PosEnc", "U-Net + Aug", "U-Net"))),
    "time-form": lambda: seeds_table("time-form.csv", ARCHITECTURE_VALUES,
                                     contrast=("form", "continuous", "discrete")),
    "prediction-target": lambda: seeds_table("prediction-target.csv", ARCHITECTURE_VALUES,
                                             contrast=("prediction", "noise", "clean")),
    "eqnet-grounding-heldout": lambda: seeds_table("eqnet-grounding-heldout.csv",
                                                   targets=GROUNDING_TARGETS),
    "fourier-heldout": lambda: seeds_table("fourier-features-heldout.csv"),
    "fourier-robustness": fourier_robustness,
    "maze-gc-heldout": lambda: seeds_table("maze-gc-heldout.csv", ARCHITECTURE_VALUES),
    "maze-gc-per-pair": maze_gc_per_pair,
    "sampling-steps": lambda: sample_sweep_table("sampling-steps.csv", "sample.steps",
                                                 "DDPM steps"),
    "temperature": lambda: sample_sweep_table("temperature.csv", "sample.temperature",
                                              "temperature"),
    "temperature-unclipped": lambda: sample_sweep_table(
        "temperature-unclipped.csv", "sample.temperature", "temperature (unclipped)",
        name="temperature", compare=("temperature.csv", "clipped", "unclipped")),
    "replanning": replanning,
    "replanning-calibration": replanning_calibration,
    "replanning-manipulation": lambda: replanning("replanning-manipulation.csv", None),
    "replanning-maze-gc": lambda: replanning("replanning-maze-gc.csv", None),
}
