"""The generated blocks of docs/reproduction-fourier.md's "The paper's own Eq-Net, grounded?": the
calibration runs of docs/sweeps/eqnet-grounding.yaml and eqnet-grounding-long.yaml per
configuration and sampled snapshot."""
import csv
import os
import re

from table_helpers import HERE, by_trial, fmt, rows_of, verdict, with_stage_values

CONFIG_KEYS = ("train.model", "train.train.horizon", "train.train.skip")

GROUNDING_TARGET_COMPLETION = 0.90  # issue 25 §3
GROUNDING_TARGET_NOVEL_AND_COMPLETE = 0.50


def grounding_config(model, horizon, skip):
    """'{architecture: eqnet, eqnet: {channels: 128, depth: 6}}' -> '128 ch, 6 blocks, KER 4, ...'."""
    def field(name, default):
        m = re.search(name + r": (\d+)", model)
        return int(m.group(1)) if m else default
    return (f"{field('channels', 64)} ch, {field('depth', 6)} hidden blocks, "
            f"KER {field('kernel_expansion_rate', 4)}, horizon {horizon} at skip {skip}")


def eqnet_grounding(name="eqnet-grounding.csv"):
    """Per configuration and sampled snapshot of the calibration run in `name` (collect and
    training seed 0): its rates; then which configurations meet the grounding target, and which
    have not been sampled yet."""
    if not os.path.exists(os.path.join(HERE, name)):
        return f"No run `docs/results/{name}` is committed yet."
    with open(os.path.join(HERE, name), newline="") as f:
        everything = list(csv.DictReader(f))
    configs = {}  # config -> {step: sample row}
    for r in everything:
        if r["stage"] != "collect":
            continue
        r = with_stage_values(name, r, CONFIG_KEYS)
        config = grounding_config(r["train.model"], r["train.train.horizon"], r["train.train.skip"])
        configs.setdefault(config, {})
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        if "sample" not in stages:
            continue
        sample = with_stage_values(name, stages["sample"], CONFIG_KEYS)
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
            lines.append(f"- {config}: no snapshot sampled: its train job did not finish in this "
                         "run (`reproduction.md`, \"Not run yet at CPU scale\").")
            continue
        best = max(steps, key=lambda step: float(steps[step]["novel_and_complete_rate"]))
        completion = float(steps[best]["completion_rate"])
        both = float(steps[best]["novel_and_complete_rate"])
        meets = (completion >= GROUNDING_TARGET_COMPLETION and
                 both >= GROUNDING_TARGET_NOVEL_AND_COMPLETE)
        missed = [f"{100 * (target - value):.1f} points on {what}"
                  for what, value, target in
                  (("completion", completion, GROUNDING_TARGET_COMPLETION),
                   ("novel and complete", both, GROUNDING_TARGET_NOVEL_AND_COMPLETE))
                  if value < target]
        if len(steps) > 1:
            first, last = min(steps), max(steps)
            novelty = [float(r["novelty_rate"]) for r in steps.values()]
            lines.append(
                f"- {config}: from {first:,} to {last:,} steps, completion "
                f"{fmt(float(steps[first]['completion_rate']), True)} → "
                f"{fmt(float(steps[last]['completion_rate']), True)}, novel and complete "
                f"{fmt(float(steps[first]['novel_and_complete_rate']), True)} → "
                f"{fmt(float(steps[last]['novel_and_complete_rate']), True)}, novelty within "
                f"{fmt(min(novelty), True)}–{fmt(max(novelty), True)}.")
        lines.append(
            f"- {config}: best at {best:,} steps, {fmt(completion, True)} completion and "
            f"{fmt(both, True)} novel and complete: "
            f"{'meets' if meets else 'short of'} the target "
            f"(≥ {fmt(GROUNDING_TARGET_COMPLETION, True, 0)} and "
            f"≥ {fmt(GROUNDING_TARGET_NOVEL_AND_COMPLETE, True, 0)})"
            f"{' by ' + ' and '.join(missed) if missed else ''}; verdict "
            f"{verdict(completion, float(steps[best]['novelty_rate']), both)}.")
    return "\n".join(lines)
