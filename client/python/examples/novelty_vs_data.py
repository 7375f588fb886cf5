"""Submits a small data-scaling sweep from Python, waits for it, and plots novelty against the
number of training trajectories (docs/python.md walks through it).

  PYTHONPATH=build/python /usr/bin/python3 client/python/examples/novelty_vs_data.py \
      --coordinator HOST:PORT --token TOKEN --out novelty-vs-data.png
"""

import argparse
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import yaml

import stitchlab


def small_data_scaling(path):
    """docs/sweeps/data-scaling-maze5.yaml at demo scale: its pipeline and its sizes, models
    a laptop trains in about a minute each."""
    with open(path) as f:
        sweep = yaml.safe_load(f)
    sweep["name"] = "python-data-scaling"
    sweep["stages"]["train"]["train"].update(steps=1500, batch_size=32)
    sweep["stages"]["sample"].update(count=50, steps=50)
    del sweep["stages"]["analyze"]
    sweep["zip"][0]["train.model"] = [
        {"architecture": "unet", "unet": {"model_dim": 16}},
        {"architecture": "eqnet", "eqnet": {"channels": 32, "depth": 4,
                                            "kernel_expansion_rate": 2}},
    ]
    sweep["parameters"]["collect.count"] = {"values": [10, 30, 100]}
    return sweep


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--coordinator", required=True)
    parser.add_argument("--token", required=True)
    parser.add_argument("--sweep-file", default="docs/sweeps/data-scaling-maze5.yaml")
    parser.add_argument("--out", default="novelty-vs-data.png")
    args = parser.parse_args()

    with stitchlab.Client(args.coordinator, args.token) as client:
        submitted = client.submit(small_data_scaling(args.sweep_file))
        print(f"sweep {submitted['id']}: {submitted['jobs_created']} new jobs, "
              f"{submitted['jobs_reused']} reused")
        done = -1
        for event in client.watch(submitted["id"], interval_ms=5000):
            if event["succeeded"] != done:  # one line per finished job
                done = event["succeeded"]
                print(f"{done}/{event['total']} succeeded, ETA {event['eta_seconds']:.0f} s",
                      flush=True)
        if event["failed"]:
            sys.exit(f"{event['failed']} jobs failed: {event['failed_jobs']}")

        results = client.results(submitted["id"], filter="stage == sample")

    results["trajectories"] = results["collect.count"].astype(int)
    results["architecture"] = results["train.model"].str.extract(r"architecture\W+(\w+)")[0]
    table = (results.groupby(["architecture", "trajectories"])[["novelty_rate", "completion_rate"]]
             .mean().reset_index())
    print(table.to_string(index=False))

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5), sharey=True)
    for ax, value, name in zip(axes, ["novelty_rate", "completion_rate"],
                               ["novelty", "completion"]):
        for architecture, rows in table.groupby("architecture"):
            ax.plot(rows["trajectories"], rows[value], marker="o", label=architecture)
        ax.set_xscale("log")
        ax.set_xlabel("training trajectories")
        ax.set_ylabel(f"{name} (fraction of plans)")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(f"{name} against data size")
    axes[0].legend()
    fig.suptitle("maze 5×5, demo-scale models, one seed")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
