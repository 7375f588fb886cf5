"""The generated blocks of docs/replanning.md's comparisons: the planners of replanning.csv
(docs/sweeps/replanning.yaml), replanning-maze-gc.csv and replanning-manipulation.csv, each as
mean ± 95 % over training seeds (per task where the sweep has several), and the comparison the
paper's Figure "replanning" makes, read from the numbers. Once replanning-compdiffuser.csv is
committed, the Maze 5×5 CompDiffuser columns are its trials (the same parallel CompDiffuser rerun
on the fixed loss, and the released code's interleaved form) in place of replanning.csv's."""
import os
import re
import statistics

from table_helpers import (GROUNDED_COMPLETION, HERE, OUTCOME_VALUES, by_trial, fmt, interval_text,
                           mean_interval, network, rates, rows_of, trial_count, verdict,
                           verdict_line, with_stage_values)

REPLANNING_VALUES = OUTCOME_VALUES + [
    ("sample", "plans_per_rollout", "plans per executed rollout", "count"),
    ("analyze", "rf_first_window", "receptive-field window, first step (states)", "count"),
    ("analyze", "equivariance_error", "shift-equivariance error", False),
    # Diffusion Policy's field over its executed episode (analyze.executed_states).
    ("analyze", "executed_field_states", "states one executed state is generated from", "count"),
    ("analyze", "executed_locality_integral", "`locality_integral` over the executed plan",
     False),
    ("analyze_stitched", "rf_first_window",
     "receptive-field window over the stitched plan, first step (states)", "count"),
    ("sample", "killed_rate", "killed", True),
    ("sample", "killed_in_first_chunk_rate", "kills before the first overlap", True),
    ("sample", "first_chunk_share", "the first chunk's share of the plan", True),
    ("sample", "killed_in_overlap_rate", "kills within an overlap", True),
    ("sample", "overlap_share", "the overlaps' share of the plan", True)]

COMPDIFFUSER_RERUN = "replanning-compdiffuser.csv"


# What planner() reads of a trial; a value the sweep does not vary comes from its stored spec.
PLANNER_KEYS = ("train.model", "train.train.horizon", "train.train.skip")
TASK_NAMES = {"block_stack": "Block-Stack", "well_plate": "Well-Plate", "lights": "Lights",
              "maze": "Maze", "maze_gc": "Maze-GC", "didactic": "Didactic"}


def planner(stages):
    """(label, control steps one plan spans) of a trial; the label starts with its task's name
    where the sweep varies the task."""
    sample = stages["sample"]
    task = re.search(r"kind: (\w+)", sample.get("collect.task", ""))
    label, span = planner_of(sample)
    return (f"{TASK_NAMES.get(task.group(1), task.group(1))}: {label}" if task else label), span


def planner_of(sample):
    model = sample["train.model"]
    net = network(model)
    ta = int(float(sample.get("sample.execution_horizon") or 0))
    chunks = int(float(sample.get("sample.chunks") or sample.get("chunks") or 0))
    horizon = int(sample["train.train.horizon"])
    skip = int(sample["train.train.skip"])
    if ta > 0:
        return f"Diffusion Policy ({net}, Ta {ta})", ta * skip
    if chunks > 0:
        overlap = int(re.search(r"neighbour_overlap: (\d+)", model).group(1))
        label = f"CompDiffuser ({net}, {chunks} × {horizon}"
        if sample.get("sample.chunk_schedule") == "interleaved":
            inpainted = sample.get("train.train.inpaint_endpoint_conditions") == "true"
            label += ", interleaved" + (", inpainted ends" if inpainted else "")
        return label + ")", (chunks * horizon - (chunks - 1) * overlap - 1) * skip
    return net, (horizon - 1) * skip


def trials(csv_name, rerun_name):
    """(label, span, stages) of every finished trial, CompDiffuser's from the rerun if present."""
    rerun = rerun_name is not None and os.path.exists(os.path.join(HERE, rerun_name))
    out = []
    for name in [csv_name] + ([rerun_name] if rerun else []):
        for _, stages in sorted(by_trial(rows_of(name)).items()):
            if not all(stage in stages for stage in ("train", "sample", "analyze")):
                continue
            stages["sample"] = with_stage_values(name, stages["sample"], PLANNER_KEYS)
            label, span = planner(stages)
            if rerun and name == csv_name and label.startswith("CompDiffuser"):
                continue
            out.append((label, span, stages))
    return out


def replanning(csv_name="replanning.csv", rerun_name=COMPDIFFUSER_RERUN):
    """Per planner: mean ± 95 % over training seeds, the runs in brackets; then the ranking, the
    verdicts and the comparison with the Eq-Net of the same task."""
    if not os.path.exists(os.path.join(HERE, csv_name)):
        return f"No run `docs/results/{csv_name}` is committed yet."
    data = {}  # planner -> value -> [runs in training-seed order]
    spans = {}  # planner -> control steps one plan spans
    for net, span, stages in trials(csv_name, rerun_name):
        spans[net] = span
        for stage, key, _, _ in REPLANNING_VALUES:
            values = data.setdefault(net, {}).setdefault((stage, key), [])
            raw = stages.get(stage, {}).get(key, "")
            if raw == "" and key == "plans_per_rollout":
                raw = "1"  # open loop: one plan per rollout
            if raw != "":  # else a value only some planners have
                values.append(float(raw))
    nets = sorted(data, key=lambda n: n.rpartition(": ")[0])  # by task, stable within one
    runs = {n: data[n][("sample", "completion_rate")] for n in nets}
    lines = ["| | " + " | ".join(f"{n} (n = {len(runs[n])})" for n in nets) + " |",
             "|---" * (len(nets) + 1) + "|"]
    for stage, key, title, rate in REPLANNING_VALUES:
        if not any(data[net][(stage, key)] for net in nets):
            continue
        lines.append(f"| {title} | " + " | ".join(
            interval_text(data[net][(stage, key)], rate) if data[net][(stage, key)] else "—"
            for net in nets) + " |")
    lines.append("| control steps one plan spans | " +
                 " | ".join(str(spans[n]) for n in nets) + " |")
    lines.append("")
    both = {n: mean_interval(data[n][("sample", "novel_and_complete_rate")]) for n in nets}
    ranked = sorted(nets, key=lambda n: (n.rpartition(": ")[0], -both[n][0]))
    lines.append("Ranked by novel and complete: " + ", ".join(
        f"{n} {fmt(both[n][0], True)}" for n in ranked) + ".")
    for net in nets:
        lines.append(verdict_line(net, [verdict(c, v, b) for c, v, b in zip(
            runs[net], data[net][("sample", "novelty_rate")],
            data[net][("sample", "novel_and_complete_rate")])]))
    lines.append("")
    for net in nets:
        task, _, name = net.rpartition(": ")
        if not name.startswith(("Diffusion Policy", "CompDiffuser")):
            continue
        eqnet = [n for n in nets if n.rpartition(": ")[0] == task and
                 n.rpartition(": ")[2].startswith("Eq-Net")]
        completion = statistics.mean(runs[net])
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


def replanning_calibration(csv_name="replanning-calibration.csv"):
    """Diffusion Policy's calibration on collect seed 0: per width, snapshot and execution
    horizon, the sampled rates and the verdict; the analyses per width; then the setting with
    the most novel-and-complete plans among those that ground, or that none does."""
    if not os.path.exists(os.path.join(HERE, csv_name)):
        return f"No run `docs/results/{csv_name}` is committed yet."
    rows = []
    fields = {}  # model_dim -> the analyze row
    for _, stages in sorted(by_trial(rows_of(csv_name)).items()):
        sample = stages.get("sample")
        if sample is None:
            continue
        width = int(sample["train.model.chi_unet.model_dim"])
        if "analyze" in stages:
            fields[width] = stages["analyze"]
        c, n, b = rates(sample)
        rows.append((width, int(sample["sample.checkpoint_step"]),
                     int(sample["sample.execution_horizon"]), c, n, b,
                     float(sample.get("plans_per_rollout") or 1)))
    if not rows:
        return f"No sample job of `docs/results/{csv_name}` has finished yet."
    lines = ["| model_dim | training steps | Ta | completion | novelty | novel and complete | "
             "plans per rollout | verdict |", "|---|---|---|---|---|---|---|---|"]
    for width, step, ta, c, n, b, plans in sorted(rows):
        lines.append(f"| {width} | {step:,} | {ta} | {fmt(c, True)} | {fmt(n, True)} | "
                     f"{fmt(b, True)} | {plans:g} | {verdict(c, n, b)} |")
    if fields:
        lines += ["", "| model_dim | receptive-field window, first step (states) | "
                  "`locality_integral` | over the executed plan | shift-equivariance error |",
                  "|---|---|---|---|---|"]
        for width, a in sorted(fields.items()):
            executed = a.get("executed_locality_integral", "")
            lines.append(f"| {width} | {fmt(float(a['rf_first_window']), 'count')} | "
                         f"{fmt(float(a['locality_integral']), False)} | "
                         f"{fmt(float(executed), False) if executed else '—'} | "
                         f"{fmt(float(a['equivariance_error']), False)} |")
    lines.append("")
    # What each budget gives: the most any setting completes, and whether every setting
    # composes there.
    for step in sorted({r[1] for r in rows}):
        at = [r for r in rows if r[1] == step]
        composed = [r for r in at if verdict(r[3], r[4], r[5]) == "composed"]
        most = max(at, key=lambda r: r[3])
        lines.append(f"- At {step:,} steps: {len(composed)} of {len(at)} settings compose; the "
                     f"most complete, model_dim {most[0]} with Ta {most[2]}, completes "
                     f"{fmt(most[3], True)} of its plans.")
    grounded = [r for r in rows if r[3] >= GROUNDED_COMPLETION]
    if grounded:
        width, step, ta, c, _, b, _ = max(grounded, key=lambda r: r[5])
        lines.append(f"- Of the settings completing ≥ {fmt(GROUNDED_COMPLETION, True)} of their "
                     f"plans, model_dim {width} at {step:,} steps with Ta {ta} has the most novel "
                     f"and complete ones: {fmt(b, True)} at {fmt(c, True)} completion.")
    else:
        best = max(rows, key=lambda r: r[3])
        lines.append(f"- No setting completes {fmt(GROUNDED_COMPLETION, True)} of its plans; the "
                     f"most, {fmt(best[3], True)}, model_dim {best[0]} at {best[1]:,} steps with "
                     f"Ta {best[2]}.")
    if len(rows) < trial_count(csv_name):
        lines.append(f"- {len(rows)} of the sweep's {trial_count(csv_name)} sample jobs have "
                     "finished.")
    return "\n".join(lines)
