"""A comparison over datasets and training seeds: per network (and checkpoint, where the sweep
samples several) and collect seed, mean ± 95 % over training seeds with each run's value, a
column over all runs of a network where it has several datasets, then each network's verdict
per run. The held-out comparisons (fourier-features-heldout, arch-compare-maze-heldout,
eqnet-grounding-heldout) and the calibration seed's architecture comparison share it."""
import os
import statistics

from table_helpers import (HERE, OUTCOME_VALUES, by_trial, fmt, interval_text, mean_interval,
                           network, rows_of, verdict, verdict_line, with_stage_values)

# Rates, not wall times: a job resumed from a checkpoint ran only part of its steps.
STEPS_PER_SECOND = ("train", "steps_per_second", "train steps/s (one thread, beside another job)",
                    "count")
FIELD_VALUES = [("analyze", "equivariance_error", "shift-equivariance error", False),
                ("analyze", "locality_integral", "`locality_integral`", False)]
HELDOUT_VALUES = OUTCOME_VALUES + FIELD_VALUES + [STEPS_PER_SECOND]
# The paper's own Eq-Net, grounded: completion ≥ 90 % and novel-and-complete ≥ 50 % over seeds.
GROUNDING_TARGETS = (("completion_rate", "completion", 0.90),
                     ("novel_and_complete_rate", "novel and complete", 0.50))
ARCHITECTURE_VALUES = OUTCOME_VALUES + [
    ("sample", "unique_outcomes", "distinct outcomes", "count"),
    ("sample", "unique_successful_outcomes", "distinct successful paths", "count"),
    ("sample", "unique_successful_novel_by_equality", "of them novel by equality", "count"),
] + FIELD_VALUES + [("train", "final_loss", "final loss", "loss"), STEPS_PER_SECOND]


# Swept train columns that are not a setting of the network's own (seeds, queue order).
NOT_SETTINGS = ("train.model", "train.train.seed", "train.priority")
# Settings with the paper's name for them ("" drops the setting from the label).
SETTING_NAMES = {("train.train.shift_augmentation", "true"): "+ Aug",
                 ("train.train.shift_augmentation", "false"): ""}


def runs_of(datasets, key):
    """One network's values of `key` over its datasets ({collect seed: {key: {train seed:
    value}}}), in collect-seed then training-seed order."""
    return [v for seed in sorted(datasets) for _, v in sorted(datasets[seed][key].items())]


def label(train, sample):
    """The network's name, with the checkpoint sampled when the sweep samples snapshots, and
    any other train setting the sweep varies ('U-Net, prediction clean'); `train` holds
    train.model."""
    settings = [SETTING_NAMES.get((key, value), f"{key.rsplit('.', 1)[1]} {value}")
                for key, value in train.items()
                if key.startswith("train.") and key not in NOT_SETTINGS and value != ""]
    step = sample.get("sample.checkpoint_step", "")
    name = network(train["train.model"], int(step) if step not in ("", "0") else None,
                   [setting for setting in settings if setting.startswith("+")])
    return ", ".join([name] + [setting for setting in settings
                               if setting and not setting.startswith("+")])


def dataset_paths(csv_name, trials):
    """{collect seed: distinct paths its demonstrations walk}, from the collect jobs' rows."""
    out = {}
    for stages in trials.values():
        collect = stages.get("collect")
        if collect and collect.get("distinct_paths", "") != "":
            collect = with_stage_values(csv_name, collect, ("collect.seed",))
            out[int(collect["collect.seed"])] = int(float(collect["distinct_paths"]))
    return out


def paths_lines(csv_name, data, trials):
    """Per network and dataset: its distinct successful paths per run beside the paths the
    dataset's demonstrations walk, and how many of them no demonstration walked."""
    walked = dataset_paths(csv_name, trials)
    lines = []
    for net in data:
        for seed in sorted(data[net]):
            v = data[net][seed]
            if "unique_successful_outcomes" not in v or seed not in walked:
                continue
            found = statistics.mean(v["unique_successful_outcomes"].values())
            new = statistics.mean(v["unique_successful_novel_by_equality"].values())
            lines.append(f"- {net}, collect seed {seed}: {found:.1f} distinct successful paths a "
                         f"run, {new:.1f} of them walked by no demonstration; the dataset's "
                         f"demonstrations walk {walked[seed]} distinct paths.")
    return lines


def target_lines(data, targets):
    """Per network, over all its runs: each (value, bound) of `targets` against its mean and 95 %
    interval, met or by how many points short."""
    lines = []
    for net in data if targets else []:
        parts = []
        for key, title, bound in targets:
            runs = runs_of(data[net], key)
            mean, half = mean_interval(runs)
            gap = 100 * (bound - mean)
            parts.append(f"{title} {fmt(mean, True)}" + (f" ± {fmt(half, True)}" if half else "") +
                         (f" against ≥ {fmt(bound, True, 0)}: " +
                          ("met" if gap <= 0 else f"{gap:.1f} points short")))
        lines.append(f"- {net}, over its {len(runs)} run{'' if len(runs) == 1 else 's'}: " +
                     "; ".join(parts) + ".")
    return lines


def contrast_lines(data, setting, first, second):
    """Per network swept over `setting` (labels '..., SETTING FIRST' and '..., SETTING SECOND'):
    completion and novel-and-complete of the second against the first, over all runs, and
    whether their 95 % intervals overlap."""
    lines = []
    for net in data:
        if not net.endswith(f", {setting} {first}"):
            continue
        other = net[:-len(f"{setting} {first}")] + f"{setting} {second}"
        if other not in data:
            continue
        parts = []
        for key, title in (("completion_rate", "completion"),
                           ("novel_and_complete_rate", "novel and complete")):
            (am, ah), (bm, bh) = (mean_interval(runs_of(d, key)) for d in (data[net], data[other]))
            apart = ah is not None and bh is not None and (am - ah > bm + bh or bm - bh > am + ah)
            parts.append(f"{title} {fmt(bm, True)} against {fmt(am, True)} (95 % intervals "
                         f"{'apart' if apart else 'overlapping'})")
        base = net[:-len(f", {setting} {first}")]
        lines.append(f"- {base}, {setting} {second} against {first}: " + "; ".join(parts) + ".")
    return lines


def ranking_lines(data, key, title, paper_order):
    """The networks ordered by their mean `key` over all runs, against the paper's order (labels,
    best first), and whether the two orders agree."""
    stats = {net: mean_interval(runs_of(data[net], key)) for net in paper_order if net in data}
    if len(stats) < 2:
        return []
    measured = sorted(stats, key=lambda net: -stats[net][0])
    shown = []
    for net in measured:
        mean, half = stats[net]
        spread = f" ± {fmt(half, 'count')}" if half else ""
        shown.append(f"{net} ({fmt(mean, 'count')}{spread})")
    order = " > ".join(shown)
    paper = [net for net in paper_order if net in stats]
    agree = "the same order" if measured == paper else "another order"
    return [f"- By {title} per run, mean ± 95 % over runs: {order}; the paper's order is "
            f"{' > '.join(paper)}: {agree}."]


def seeds_table(csv_name, values=HELDOUT_VALUES, targets=(), contrast=None, ranking=None):
    if not os.path.exists(os.path.join(HERE, csv_name)):
        return f"No run `docs/results/{csv_name}` is committed yet."
    data = {}  # network -> collect seed -> value -> {train seed: value}
    trials = by_trial(rows_of(csv_name))
    complete = {t: s for t, s in trials.items()
                if all(stage in s for stage in ("train", "sample", "analyze"))}
    if not complete:
        return f"No trial of `docs/results/{csv_name}` has finished all its jobs yet."
    models = {}  # label -> the train.model specs it stands for: one, or the table would mix them
    for _, stages in sorted(complete.items()):
        train = with_stage_values(csv_name, stages["train"], ("train.model",))
        net = label(train, stages["sample"])
        models.setdefault(net, set()).add(train["train.model"])
        if len(models[net]) > 1:
            raise ValueError(f"{csv_name}: '{net}' names several networks: {sorted(models[net])}")
        sample = with_stage_values(csv_name, stages["sample"], ("collect.seed",))
        collect_seed, train_seed = int(sample["collect.seed"]), int(sample["train.train.seed"])
        for stage, key, _, _ in values:
            data.setdefault(net, {}).setdefault(collect_seed, {}).setdefault(key, {})[
                train_seed] = float(stages[stage][key])
    several = any(len(seeds) > 1 for seeds in data.values())
    columns = [(net, seed) for net in data for seed in sorted(data[net])] + \
              ([(net, None) for net in data] if several else [])
    header = []
    for net, seed in columns:
        if seed is None:
            header.append(f"{net}: all runs")
        else:
            seeds = ", ".join(str(s) for s in sorted(data[net][seed]["completion_rate"]))
            header.append(f"{net}: collect seed {seed} (training seeds {seeds})")
    lines = ["| | " + " | ".join(header) + " |", "|---" * (len(columns) + 1) + "|"]
    for _, key, title, rate in values:
        cells = []
        for net, seed in columns:
            found = runs_of({seed: data[net][seed]} if seed is not None else data[net], key)
            cells.append(interval_text(found, rate) if seed is not None else
                         interval_text(found, rate, runs=False) + f" (n = {len(found)})")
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
    lines.extend(paths_lines(csv_name, data, trials))
    lines.extend(target_lines(data, targets))
    if contrast:
        lines.extend(contrast_lines(data, *contrast))
    if ranking:
        lines.extend(ranking_lines(data, *ranking))
    if len(complete) < len(trials):
        lines.append(f"- {len(trials) - len(complete)} of the CSV's {len(trials)} trials have not "
                     "finished all their jobs; the table holds the others.")
    return "\n".join(lines)
