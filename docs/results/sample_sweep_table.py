"""A sweep of one sample setting over trained networks (sampling-steps.yaml's DDPM steps,
temperature.yaml's temperature): per network and value, completion and novel-and-complete as
means over training seeds, then, per network, where completion starts, ends and ranges."""
import os
import statistics

from table_helpers import HERE, by_trial, fmt, network, rows_of, with_stage_values


def completions(csv_name, key):
    """{network: {value: [(completion, novel and complete) per training seed]}}."""
    data = {}
    for _, stages in sorted(by_trial(rows_of(csv_name)).items()):
        if "sample" not in stages:
            continue
        sample = with_stage_values(csv_name, stages["sample"], ("train.model",))
        value = float(sample[key])
        data.setdefault(network(sample["train.model"]), {}).setdefault(value, []).append(
            (float(sample["completion_rate"]), float(sample["novel_and_complete_rate"])))
    return data


def sample_sweep_table(csv_name, key, title, name=None, compare=None):
    """`key`: the swept sample column ('sample.steps'); `title`: its name in the table's header,
    `name` in the text (default: the title); `compare`: (CSV, label, own label) of the same sweep
    under another sampler, whose completion at the largest value the text sets beside this one's."""
    if not os.path.exists(os.path.join(HERE, csv_name)):
        return f"No run `docs/results/{csv_name}` is committed yet."
    name = name or title
    data = completions(csv_name, key)
    values = sorted({v for per in data.values() for v in per})
    shown = [f"{v:g}" for v in values]
    lines = [f"| {title} | " + " | ".join(shown) + " |", "|---" * (len(values) + 1) + "|"]
    for net, per in data.items():
        cells = []
        for v in values:
            runs = per.get(v, [])
            cells.append(f"{fmt(statistics.mean(c for c, _ in runs), True)} "
                         f"({fmt(statistics.mean(b for _, b in runs), True)}, n = {len(runs)})"
                         if runs else "")
        lines.append(f"| {net}: completion (novel and complete) | " + " | ".join(cells) + " |")
    lines.append("")
    for net, per in data.items():
        completion = {v: statistics.mean(c for c, _ in runs) for v, runs in per.items()}
        first, last = min(completion), max(completion)
        lines.append(f"- {net}: completion {fmt(completion[first], True)} at {name} {first:g}, "
                     f"{fmt(completion[last], True)} at {last:g}; from "
                     f"{fmt(min(completion.values()), True)} to "
                     f"{fmt(max(completion.values()), True)} over the {len(completion)} values.")
    if compare and os.path.exists(os.path.join(HERE, compare[0])):
        other = completions(compare[0], key)
        top = values[-1]
        parts = []
        for net, per in data.items():
            if top in per and top in other.get(net, {}):
                mine = statistics.mean(c for c, _ in per[top])
                theirs = statistics.mean(c for c, _ in other[net][top])
                parts.append(f"{net} {fmt(mine, True)} {compare[2]}, {fmt(theirs, True)} "
                             f"{compare[1]}")
        if parts:
            lines.append(f"- At {name} {top:g}, completion: " + "; ".join(parts) + ".")
    return "\n".join(lines)
