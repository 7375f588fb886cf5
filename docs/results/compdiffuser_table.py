"""The generated blocks of docs/replanning.md's CompDiffuser sections, all on collect seed 0:
compdiffuser-calibration.yaml (endpoint-conditioned windows × endpoint handling, 10,000 steps)
with compdiffuser-budget.yaml (snapshots of a longer training); compdiffuser-schedule.yaml (the
released code's schedule and training × prediction target); compdiffuser-backbone.yaml (the
U-Net and the Eq-Net as chunk networks, and where their agents were killed)."""
import math
import os

from table_helpers import GROUNDED_COMPLETION, HERE, by_trial, fmt, network, rows_of

VALUES = [("success_rate", "success", True), ("completion_rate", "completion", True),
          ("novelty_rate", "novelty", True),
          ("novel_and_complete_rate", "novel and complete", True),
          ("unique_outcomes", "distinct outcomes", "count")]


# train.train.endpoint_conditions where a file fixes it rather than varying it (so the CSV has
# no column for it).
FIXED_ENDPOINT_CONDITIONS = {"compdiffuser-budget.csv": 0.25}


def rows(name):
    """(endpoint_conditions, chunk_endpoints, trained steps, sample row) per sampled trial."""
    out = []
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        sample, train = stages.get("sample"), stages.get("train")
        if sample is None or train is None:
            continue
        conditions = float(sample.get("train.train.endpoint_conditions",
                                      FIXED_ENDPOINT_CONDITIONS.get(name)))
        steps = int(sample.get("trained_steps") or sample.get("sample.checkpoint_step") or
                    train["steps_run"])
        out.append((conditions, sample["sample.chunk_endpoints"], steps, sample))
    return out


def compdiffuser_calibration():
    """One line per sampled trial; then the best completion seen and where."""
    found = [n for n in ("compdiffuser-calibration.csv", "compdiffuser-budget.csv")
             if os.path.exists(os.path.join(HERE, n))]
    if not found:
        return "No run of CompDiffuser's calibration is committed yet."
    lines = ["| file | endpoint-conditioned windows | endpoints at sampling | training steps | " +
             " | ".join(title for _, title, _ in VALUES) + " |",
             "|---" * (4 + len(VALUES)) + "|"]
    best = None
    for name in found:
        for conditions, endpoints, steps, sample in sorted(rows(name), key=lambda r: r[:3]):
            cells = [fmt(float(sample[key]), rate) for key, _, rate in VALUES]
            lines.append(f"| `{name[:-4]}` | {conditions:g} | `{endpoints}` | {steps:,} | " +
                         " | ".join(cells) + " |")
            completion = float(sample["completion_rate"])
            if best is None or completion > best[0]:
                best = (completion, conditions, endpoints, steps, name[:-4])
    lines.append("")
    completion, conditions, endpoints, steps, name = best
    if completion == 0:
        lines.append("No trial completes a plan: neither the endpoint handling, nor the fraction "
                     "of endpoint-conditioned windows, nor the budget tried grounds the chunk "
                     "network on this dataset.")
    else:
        lines.append(f"The best completion, {fmt(completion, True)}, is `{name}`'s at "
                     f"{conditions:g} endpoint-conditioned windows, `{endpoints}`, {steps:,} "
                     "steps.")
    return "\n".join(lines)


SCHEDULE_VALUES = VALUES + [("plans_per_second", "plans/s (one thread)", "count")]


def compdiffuser_schedule():
    """compdiffuser-schedule.csv: one line per sampled trial (prediction target × training with
    or without the endpoints inpainted × schedule), then the best completion and how many
    trials ground."""
    name = "compdiffuser-schedule.csv"
    if not os.path.exists(os.path.join(HERE, name)):
        return "No run of `compdiffuser-schedule.yaml` is committed yet."
    lines = ["| prediction | endpoints inpainted in training | chunk schedule | " +
             " | ".join(title for _, title, _ in SCHEDULE_VALUES) + " |",
             "|---" * (3 + len(SCHEDULE_VALUES)) + "|"]
    found = []
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        sample = stages.get("sample")
        if sample is None:
            continue
        target = sample["train.diffusion.prediction"]
        inpainted = sample["train.train.inpaint_endpoint_conditions"] == "true"
        schedule = sample["sample.chunk_schedule"]
        found.append((float(sample["completion_rate"]), target, inpainted, schedule))
        cells = [fmt(float(sample[key]), rate if key != "plans_per_second" else False)
                 for key, _, rate in SCHEDULE_VALUES]
        lines.append(f"| {target} | {'yes' if inpainted else 'no'} | `{schedule}` | " +
                     " | ".join(cells) + " |")
    lines.append("")
    for target in sorted({f[1] for f in found}):
        mine = [f for f in found if f[1] == target]
        completion, _, inpainted, schedule = max(mine)
        grounded = sum(f[0] >= GROUNDED_COMPLETION for f in mine)
        if completion == 0:
            lines.append(f"- {target.capitalize()} prediction: no trial completes a plan.")
        else:
            lines.append(
                f"- {target.capitalize()} prediction: the best completion, {fmt(completion, True)}, "
                f"is the `{schedule}` schedule's from the network trained "
                f"{'with' if inpainted else 'without'} its endpoints inpainted; {grounded} of "
                f"{len(mine)} trials reach the {fmt(GROUNDED_COMPLETION, True)} at which a "
                "planner counts as grounded.")
    return "\n".join(lines)


def wilson(successes, n, z=1.96):
    """The 95 % Wilson score interval of a binomial proportion."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def kill_cell(sample, rate_key, share_key):
    """'17.2 % (29 of 169; 12.2–23.6 %)' for the kills a rate key counts, and where the Wilson
    interval lies against the share the part covers: 'more', 'less' or 'as'."""
    killed = round(float(sample["killed_rate"]) * float(sample["samples"]))
    inside = round(float(sample[rate_key]) * killed)
    low, high = wilson(inside, killed)
    share = float(sample[share_key])
    where = "more" if low > share else "less" if high < share else "as"
    text = (f"{fmt(inside / killed if killed else 0, True)} ({inside} of {killed}; "
            f"{fmt(low, True)}–{fmt(high, True)})")
    return text, where


def compdiffuser_backbone():
    """compdiffuser-backbone.csv: per backbone and schedule the outcomes and where the agent was
    killed; then, per trial, whether kills fall within the overlaps, and before the first
    overlap, more or less often than those parts' share of the plan (95 % Wilson intervals)."""
    name = "compdiffuser-backbone.csv"
    if not os.path.exists(os.path.join(HERE, name)):
        return "No run of `compdiffuser-backbone.yaml` is committed yet."
    keys = [("success_rate", "success"), ("completion_rate", "completion"),
            ("novelty_rate", "novelty"), ("novel_and_complete_rate", "novel and complete"),
            ("killed_rate", "killed")]
    parts = [("killed_in_overlap_rate", "overlap_share", "within an overlap"),
             ("killed_in_first_chunk_rate", "first_chunk_share", "before the first overlap")]
    lines = ["| chunk network | chunks × overlap | windows at a start | chunk schedule | " +
             " | ".join(t for _, t in keys) +
             " | kills within overlaps (95 % interval) | overlaps' share of the plan "
             "| kills before the first overlap | first chunk's share |",
             "|---" * (8 + len(keys)) + "|"]
    notes = []
    phrase = {"more": "more often than", "less": "less often than", "as": "about as often as"}
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        sample = stages.get("sample")
        if sample is None:
            continue
        net = network(sample["train.model"])
        schedule = sample["sample.chunk_schedule"]
        starts = float(sample.get("train.train.start_windows") or 0)
        shape = f"{int(float(sample['chunks']))} × {int(float(sample['neighbour_overlap']))}"
        cells, wheres = [], []
        for rate_key, share_key, _ in parts:
            text, where = kill_cell(sample, rate_key, share_key)
            cells += [text, fmt(float(sample[share_key]), True)]
            wheres.append(where)
        lines.append(f"| {net} | {shape} | {starts:g} | `{schedule}` | " +
                     " | ".join(fmt(float(sample[k]), True) for k, _ in keys) + " | " +
                     " | ".join(cells) + " |")
        notes.append(f"- {net}, {shape}, {starts:g} of the windows at a start, `{schedule}`: "
                     f"{fmt(float(sample['completion_rate']), True)} "
                     f"complete, {fmt(float(sample['killed_rate']), True)} killed; the fatal "
                     "entries into blocks lie " + " and ".join(
                         f"{label} {phrase[where]} that part's share of the plan would give"
                         for (_, _, label), where in zip(parts, wheres)) + ".")
    completions = [float(stages["sample"]["completion_rate"])
                   for _, stages in by_trial(rows_of(name)).items() if "sample" in stages]
    grounded = sum(c >= GROUNDED_COMPLETION for c in completions)
    notes.append(f"- {grounded} of {len(completions)} trials reach the "
                 f"{fmt(GROUNDED_COMPLETION, True)} completion at which a planner counts as "
                 f"grounded; the best completes {fmt(max(completions), True)}.")
    return "\n".join(lines + [""] + notes)
