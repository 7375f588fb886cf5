"""What the generators of tables.py and its companion modules share: the committed CSVs'
rows, labels, the 95 % interval cells and the demo's verdict thresholds."""
import csv
import functools
import math
import os
import re
import statistics

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))

# Student's t 0.975 quantiles for 1..10 degrees of freedom (metrics/confidence.h has the same).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228]

# The demo's thresholds (report/verdict.h).
COMPOSED_NOVEL_AND_COMPLETE = 0.25
MEMORIZED_COMPLETION = 0.80
MEMORIZED_NOVELTY = 0.05
GROUNDED_COMPLETION = 0.50

# The rows of a sample job's outcomes that the held-out and replanning tables share.
OUTCOME_VALUES = [("sample", "success_rate", "success", True),
                  ("sample", "completion_rate", "completion", True),
                  ("sample", "novelty_rate", "novelty", True),
                  ("sample", "novel_and_complete_rate", "novel and complete", True),
                  ("sample", "unique_novel_and_complete", "distinct novel complete paths", "count")]


def rows_of(name):
    with open(os.path.join(HERE, name), newline="") as f:
        return [r for r in csv.DictReader(f) if r["state"] == "succeeded"]


@functools.lru_cache(maxsize=None)
def stored_stages(name):
    """The `stages` of the stored spec beside a CSV (NAME.csv -> NAME.sweep.yaml; `name` a file
    beside this script, or a path), read once."""
    with open(os.path.join(HERE, name[:-len(".csv")] + ".sweep.yaml")) as f:
        return yaml.safe_load(f)["stages"]


@functools.lru_cache(maxsize=None)
def trial_count(name):
    """The number of trials of the stored spec beside a CSV: the product of its grid
    parameters' value counts, with the `--set 'parameters.KEY=...'` overrides of its
    `# regenerate:` line applied, and its zip groups' lengths (sweeps with random draws are not
    counted here)."""
    with open(os.path.join(HERE, name[:-len(".csv")] + ".sweep.yaml")) as f:
        text = f.read()
    spec = yaml.safe_load(text)
    parameters = dict(spec.get("parameters") or {})
    regenerate = re.search(r"^# regenerate: (.*)$", text, re.M)
    for override in re.findall(r"--set '([^']*)'", regenerate.group(1) if regenerate else ""):
        path, _, value = override.partition("=")
        if path.startswith("parameters."):
            parameters[path[len("parameters."):]] = yaml.safe_load(value)
    count = 1
    for setting in parameters.values():
        count *= len(setting["values"])
    for group in spec.get("zip") or []:
        count *= len(next(iter(group.values())))
    return count


def with_stage_values(name, row, keys):
    """`row` with each of `keys` ('train.model', 'train.train.horizon': a stage path) that the CSV
    lacks, because the sweep does not vary it, read from its stored spec (stored_stages), in the
    CSV's flow form."""
    missing = [k for k in keys if not row.get(k)]
    if not missing:
        return row
    row = dict(row)
    for key in missing:
        node = stored_stages(name)
        for part in key.split("."):
            node = node[part]
        row[key] = (yaml.safe_dump(node, default_flow_style=True, sort_keys=False).strip()
                    if isinstance(node, dict) else str(node))
    return row


def network(model, steps=None, variants=()):
    """'{architecture: eqnet, eqnet: {..., fourier_features: 8}}' -> 'Eq-Net + Fourier'; a
    positional encoding adds ' + PosEnc', and each of `variants` (a training setting's name,
    '+ Aug') follows, before the training steps."""
    arch = re.search(r"architecture: (\w+)", model).group(1)
    name = {"eqnet": "Eq-Net", "unet": "U-Net", "dit": "DiT", "chi_unet": "Chi U-Net"}.get(arch, arch)
    if re.search(r"fourier_features: \d+", model):
        name += " + Fourier"
    if re.search(r"positional_encoding: (released|standard)", model):
        name += " + PosEnc"
    name += "".join(f" {variant}" for variant in variants)
    return f"{name}, {int(steps):,} steps" if steps else name


def mean_interval(values):
    """'59.0 % ± 4.1' style parts: (mean, half width of the 95 % Student-t interval)."""
    m = statistics.mean(values)
    if len(values) < 2:
        return m, None
    half = T975[len(values) - 2] * statistics.stdev(values) / math.sqrt(len(values))
    return m, half


def fmt(value, rate, digits=1):
    """rate: True (a fraction, shown in percent), "count" (one decimal), "loss" (four), or
    False (two)."""
    if rate == "loss":
        return f"{value:.4f}"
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


def rates(sample):
    """A sample row's (completion, novelty, novel and complete), as fractions."""
    return tuple(float(sample[k]) for k in ("completion_rate", "novelty_rate",
                                            "novel_and_complete_rate"))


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
