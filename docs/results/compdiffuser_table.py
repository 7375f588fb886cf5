"""The generated block of docs/replanning.md's "CompDiffuser's calibration": the trials of
docs/sweeps/compdiffuser-calibration.yaml (endpoint-conditioned windows × endpoint handling,
10,000 steps) and of compdiffuser-budget.yaml (snapshots of a longer training), collect seed 0."""
import os

from table_helpers import GROUNDED_COMPLETION, HERE, by_trial, fmt, rows_of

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
