"""The generated block of docs/reproduction.md's "Conventions": docs/sweeps/conventions.yaml,
each convention the Maze 5×5 tables use beside its alternative, on the same trained networks
(held-out collect seed 1, training seeds 0-2): per network, mean ± 95 % over seeds, then for each
alternative whether its interval overlaps the tables' convention."""
import os

from table_helpers import HERE, by_trial, fmt, interval_text, mean_interval, network, rows_of

# (stage, key, what the row measures, rate) with each alternative stage; the first stage of each
# group is the tables' convention.
GROUPS = [
    ("completion", "completion_rate", True,
     [("sample", "x̂0 clipped (the tables')"), ("sample_unclipped", "unclipped")]),
    ("novelty", "novelty_rate", True,
     [("sample", "x̂0 clipped (the tables')"), ("sample_unclipped", "unclipped")]),
    ("novel and complete", "novel_and_complete_rate", True,
     [("sample", "x̂0 clipped (the tables')"), ("sample_unclipped", "unclipped")]),
    ("receptive-field window, first step (states)", "rf_first_window", "count",
     [("analyze", "∂x̂0/∂x_t, 16 samples (the tables')"),
      ("analyze_sampler_step", "∂x_(t−1)/∂x_t, 16 samples"),
      ("analyze_50", "∂x̂0/∂x_t, 50 samples")]),
    ("receptive-field window, last step (states)", "rf_last_window", "count",
     [("analyze", "∂x̂0/∂x_t, 16 samples (the tables')"),
      ("analyze_sampler_step", "∂x_(t−1)/∂x_t, 16 samples"),
      ("analyze_50", "∂x̂0/∂x_t, 50 samples")]),
    ("`locality_integral`", "locality_integral", False,
     [("analyze", "∂x̂0/∂x_t, 16 samples (the tables')"),
      ("analyze_sampler_step", "∂x_(t−1)/∂x_t, 16 samples"),
      ("analyze_50", "∂x̂0/∂x_t, 50 samples")]),
]


def collect(name):
    """network -> (stage, key) -> [values in training-seed order]."""
    data = {}
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        if "train" not in stages:
            continue
        net = network(stages["train"]["train.model"])
        for _, key, _, alternatives in GROUPS:
            for stage, _ in alternatives:
                if stages.get(stage, {}).get(key, "") != "":
                    data.setdefault(net, {}).setdefault((stage, key), []).append(
                        float(stages[stage][key]))
    return data


def rerun_differences(name):
    """The largest difference, in rate points, between the tables' convention rows and the same
    jobs' values in fourier-features-heldout.csv (collect seed 1), over completion, novelty and
    novel and complete; None when that file is absent."""
    held = os.path.join(HERE, "fourier-features-heldout.csv")
    if not os.path.exists(held):
        return None
    before = {}
    for _, stages in by_trial(rows_of("fourier-features-heldout.csv")).items():
        sample = stages.get("sample")
        if sample and sample["collect.seed"] == "1":
            before[sample["job"]] = sample
    largest, compared = 0.0, 0
    for _, stages in by_trial(rows_of(name)).items():
        sample = stages.get("sample")
        if sample is None or sample["job"] not in before:
            continue
        compared += 1
        for key in ("completion_rate", "novelty_rate", "novel_and_complete_rate"):
            largest = max(largest, abs(float(sample[key]) - float(before[sample["job"]][key])))
    return largest, compared


def overlaps(a, b):
    (am, ah), (bm, bh) = mean_interval(a), mean_interval(b)
    if ah is None or bh is None:
        return None
    return not (am - ah > bm + bh or bm - bh > am + ah)


def conventions():
    name = "conventions.csv"
    if not os.path.exists(os.path.join(HERE, name)):
        return "No run of `conventions.yaml` is committed yet."
    data = collect(name)
    nets = list(data)
    n = {net: max(len(v) for v in data[net].values()) for net in nets}
    lines = ["| | convention | " + " | ".join(f"{net} (n = {n[net]})" for net in nets) + " |",
             "|---" * (len(nets) + 2) + "|"]
    notes = []
    for title, key, rate, alternatives in GROUPS:
        for i, (stage, label) in enumerate(alternatives):
            cells = [interval_text(data[net].get((stage, key), []), rate)
                     if data[net].get((stage, key)) else "—" for net in nets]
            lines.append(f"| {title if i == 0 else ''} | {label} | " + " | ".join(cells) + " |")
            if i == 0:
                continue
            for net in nets:
                base, alt = data[net].get((alternatives[0][0], key)), data[net].get((stage, key))
                if not base or not alt:
                    continue
                apart = overlaps(base, alt)
                if apart is False:
                    notes.append(
                        f"- {net}, {title}: {label} gives {fmt(mean_interval(alt)[0], rate)} "
                        f"against the convention's {fmt(mean_interval(base)[0], rate)}; their "
                        "95 % intervals do not overlap.")
    lines.append("")
    lines.extend(notes or ["- Every alternative's 95 % interval overlaps the tables' convention "
                           "for both networks."])
    eq = [n for n in nets if n.startswith("Eq-Net")]
    un = [n for n in nets if n.startswith("U-Net")]
    if eq and un:
        ratios = []
        for stage, label in GROUPS[-1][3]:
            a, b = data[eq[0]].get((stage, "locality_integral")), data[un[0]].get(
                (stage, "locality_integral"))
            if a and b:
                ratios.append(f"{mean_interval(b)[0] / mean_interval(a)[0]:.2f} ({label})")
        lines.append(f"- The {un[0]}'s `locality_integral` over the {eq[0]}'s: " +
                     ", ".join(ratios) + ".")
    rerun = rerun_differences(name)
    if rerun and rerun[1]:
        largest, compared = rerun
        lines.append(
            f"- The convention's sample jobs are {compared} of `fourier-features-heldout.yaml`'s, "
            "rerun by a later build: " +
            ("their rates repeat that file's exactly." if largest == 0 else
             f"their rates differ from that file's by at most {100 * largest:.1f} points."))
    return "\n".join(lines)
