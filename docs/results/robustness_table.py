"""The generated block of docs/reproduction-fourier.md's "Robustness": the variants of
docs/sweeps/fourier-robustness.yaml and fourier-dit-control.yaml beside the Eq-Net + Fourier
K = 8 of fourier-features-heldout.yaml on the same held-out dataset (collect seed 1), per
training seed;
each Eq-Net variant against that reference, and a control network with the features against
the same network without them."""
import os
import re

from table_helpers import (HERE, by_trial, fmt, interval_text, mean_interval, network, rows_of,
                           verdict, verdict_line)

VALUES = [("sample", "success_rate", "success", True),
          ("sample", "completion_rate", "completion", True),
          ("sample", "novelty_rate", "novelty", True),
          ("sample", "novel_and_complete_rate", "novel and complete", True),
          ("sample", "unique_novel_and_complete", "distinct novel complete paths", "count"),
          ("analyze", "equivariance_error", "shift-equivariance error", False),
          ("analyze", "locality_integral", "`locality_integral`", False)]

REFERENCE = "Eq-Net + Fourier K = 8 (fourier-features-heldout)"


def variant(model):
    """network()'s label with the number of bands: '{architecture: eqnet, eqnet: {...,
    fourier_features: 4}}' -> 'Eq-Net + Fourier K = 4'."""
    k = re.search(r"fourier_features: (\d+)", model)
    name = network(model)
    return name.replace(" + Fourier", f" + Fourier K = {k.group(1)}") if k else name


def baseline(net, nets):
    """What a variant is held against: an Eq-Net's is the reference; another network's with
    features is the same network without them (None where there is none)."""
    if net.startswith("Eq-Net"):
        return REFERENCE
    plain = re.sub(r" \+ Fourier K = \d+", "", net)
    return plain if plain != net and plain in nets else None


def collect(name, keep, label):
    """{network: {value: {train seed: value}}} of the trials of `name` that `keep` accepts."""
    data = {}
    for _, stages in sorted(by_trial(rows_of(name)).items()):
        if not all(stage in stages for stage in ("train", "sample", "analyze")):
            continue
        if not keep(stages):
            continue
        net = label(stages["train"]["train.model"])
        seed = int(stages["sample"]["train.train.seed"])
        for stage, key, _, _ in VALUES:
            data.setdefault(net, {}).setdefault(key, {})[seed] = float(stages[stage][key])
    return data


def fourier_robustness():
    """Per network: mean ± 95 % over training seeds (runs in brackets); then each variant's
    novel-and-complete and completion against the reference's, and the verdicts per run."""
    if not os.path.exists(os.path.join(HERE, "fourier-robustness.csv")):
        return "No run `docs/results/fourier-robustness.csv` is committed yet."
    data = collect("fourier-features-heldout.csv",
                   lambda s: s["sample"]["collect.seed"] == "1" and
                   "architecture: eqnet" in s["train"]["train.model"] and
                   "fourier_features: 8" in s["train"]["train.model"],
                   lambda _: REFERENCE)
    data.update(collect("fourier-robustness.csv", lambda _: True, variant))
    control = os.path.exists(os.path.join(HERE, "fourier-dit-control.csv"))
    if control:
        data.update(collect("fourier-dit-control.csv", lambda _: True, variant))
    nets = list(data)
    lines = ["| | " + " | ".join(f"{n} (training seeds "
                                 f"{', '.join(str(s) for s in sorted(data[n]['completion_rate']))})"
                                 for n in nets) + " |",
             "|---" * (len(nets) + 1) + "|"]
    for _, key, title, rate in VALUES:
        cells = [interval_text([v for _, v in sorted(data[n][key].items())], rate) for n in nets]
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    lines.append("")
    # Each variant against its baseline; a control with the features also against the
    # reference, the Eq-Net with the same features.
    pairs = []
    for net in nets:
        against = baseline(net, nets)
        if net == REFERENCE or against not in data:
            continue
        pairs.append((net, against))
        if against != REFERENCE and REFERENCE in data and " + Fourier K = 8" in net:
            pairs.append((net, REFERENCE))
    for net, against in pairs:
        ref = data[against]
        name = ("the Eq-Net + Fourier K = 8 reference's" if against == REFERENCE
                else f"the {against}'s")
        for key, title in (("novel_and_complete_rate", "novel-and-complete rate"),
                           ("completion_rate", "completion"), ("novelty_rate", "novelty")):
            vm, vh = mean_interval(list(data[net][key].values()))
            rm, rh = mean_interval(list(ref[key].values()))
            if vh is None or rh is None:
                spread = "one run on a side, no interval"
            elif vm - vh > rm + rh or rm - rh > vm + vh:
                spread = "the 95 % intervals do not overlap"
            else:
                spread = "the 95 % intervals overlap"
            lines.append(f"- {net}: {title} {fmt(vm, True)} against {name} "
                         f"{fmt(rm, True)} ({100 * (vm - rm):+.1f} points; {spread}).")
    for net in nets:
        v = data[net]
        lines.append(verdict_line(net, [verdict(v["completion_rate"][t], v["novelty_rate"][t],
                                                v["novel_and_complete_rate"][t])
                                        for t in sorted(v["completion_rate"])]))
    if not control:
        lines.append("- The DiT control (`fourier-dit-control.yaml`): no run "
                     "`docs/results/fourier-dit-control.csv` is committed yet.")
    return "\n".join(lines)
