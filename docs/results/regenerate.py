#!/usr/bin/env python3
"""Regenerates the tables in docs/ from the result CSVs committed beside this script, and checks
that every sweep file the docs cite exists and validates.

Each generated block in a Markdown file sits between

    <!-- generated: NAME -->
    ...
    <!-- end generated -->

and is the output of the generator NAME (tables.py's GENERATORS), computed from its CSV files (each one
`stitchlab --format csv results SWEEP` of a documented run, stored beside `stitchlab sweep spec
SWEEP`, the file and `--set` overrides that regenerate it). Texts that interpret results are
generated too, from the same numbers. A sweep still running may be committed as it stands: a
line `# partial: WHY` added to its stored spec lets the CSV hold some of each stage's jobs
(never others), and its generator must say what is missing.

    python3 docs/results/regenerate.py                 # rewrite the blocks in place
    python3 docs/results/regenerate.py --check \\
        --cli build/client/stitchlab                   # fail if a block or a citation is stale

The check is the ctest `docs_results_test`.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from tables import GENERATORS  # noqa: E402

BLOCK = re.compile(r"(<!-- generated: ([\w-]+) -->\n)(.*?)(<!-- end generated -->)", re.S)


def doc_files():
    docs = [os.path.join(ROOT, "README.md")]
    for folder, _, files in os.walk(os.path.join(ROOT, "docs")):
        docs += [os.path.join(folder, f) for f in files if f.endswith(".md")]
    return sorted(docs)


def regenerate(check):
    stale = []
    for path in doc_files():
        with open(path) as f:
            text = f.read()

        def replace(match):
            name = match.group(2)
            if name not in GENERATORS:
                stale.append(f"{os.path.relpath(path, ROOT)}: unknown generated block '{name}'")
                return match.group(0)
            try:
                body = GENERATORS[name]() + "\n"
            except (OSError, KeyError, ValueError) as error:
                stale.append(f"{os.path.relpath(path, ROOT)}: block '{name}' cannot be "
                             f"computed: {error!r}")
                return match.group(0)
            if body != match.group(3):
                if check:
                    stale.append(f"{os.path.relpath(path, ROOT)}: block '{name}' differs from "
                                 f"its CSVs (run docs/results/regenerate.py)")
                else:
                    print(f"{os.path.relpath(path, ROOT)}: block '{name}' updated")
            return match.group(1) + body + match.group(4)

        new = BLOCK.sub(replace, text)
        if not check and new != text:
            with open(path, "w") as f:
                f.write(new)
    return stale


def check_citations(cli):
    """Every docs/sweeps/*.yaml the docs name exists and validates; every CSV has its spec."""
    problems = []
    cited = set()
    for path in doc_files():
        with open(path) as f:
            text = f.read()
        for name in re.findall(r"(?:docs/sweeps/)?([\w.-]+\.yaml)", text):
            if os.path.exists(os.path.join(ROOT, "docs", "sweeps", name)):
                cited.add(name)
            elif "docs/sweeps/" + name in text:
                problems.append(f"{os.path.relpath(path, ROOT)}: cites docs/sweeps/{name}, "
                                f"which does not exist")
    for name in sorted(cited):
        if cli:
            done = subprocess.run([cli, "sweep", "validate", os.path.join(ROOT, "docs", "sweeps",
                                                                           name)],
                                  capture_output=True, text=True)
            if done.returncode != 0:
                problems.append(f"docs/sweeps/{name} does not validate: "
                                f"{done.stderr.strip() or done.stdout.strip()}")
    for name in sorted(os.listdir(HERE)):
        if not name.endswith(".csv"):
            continue
        spec = os.path.join(HERE, name[:-4] + ".sweep.yaml")
        if not os.path.exists(spec):
            problems.append(f"docs/results/{name}: no {os.path.basename(spec)} (its stored spec)")
            continue
        with open(spec) as f:
            spec_text = f.read()
        regen = re.search(r"^# regenerate: (.*)$", spec_text, re.M)
        # A sweep still running may be committed as it stands, marked so in its stored spec:
        # its CSV then holds some of each stage's jobs rather than all.
        partial = re.search(r"^# partial: ", spec_text, re.M) is not None
        if regen is None:
            problems.append(f"docs/results/{os.path.basename(spec)}: no '# regenerate:' line")
            continue
        command = regen.group(1)
        submit = re.match(r"stitchlab sweep submit (\S+)(.*)$", command)
        if submit is None:
            # Another command (a script): the files it names must exist.
            for token in command.split():
                if "/" in token and not token.startswith("--") and "=" not in token and \
                        not os.path.exists(os.path.join(ROOT, token)) and \
                        not token.startswith(("build/", "/usr/")):
                    problems.append(f"docs/results/{os.path.basename(spec)}: regenerates with "
                                    f"{token}, which does not exist")
            continue
        if not os.path.exists(os.path.join(ROOT, submit.group(1))):
            problems.append(f"docs/results/{os.path.basename(spec)}: regenerates from "
                            f"{submit.group(1)}, which does not exist")
        elif cli:
            # The command must give the CSV's jobs, every job of each stage the CSV holds (a CSV
            # may be filtered to some stages): job ids are hashes of their specs.
            overrides = re.findall(r"--set '([^']*)'", submit.group(2))
            args = [cli, "sweep", "validate", os.path.join(ROOT, submit.group(1))]
            for o in overrides:
                args += ["--set", o]
            done = subprocess.run(args, capture_output=True, text=True)
            if done.returncode != 0:
                problems.append(f"docs/results/{os.path.basename(spec)}: its command does not "
                                f"validate: {done.stderr.strip()}")
                continue
            expected = {}  # stage -> job ids
            for stage, job in re.findall(r"^  (\S+) \(.*  job ([0-9a-f]{16})$", done.stdout,
                                         re.M):
                expected.setdefault(stage, set()).add(job)
            with open(os.path.join(HERE, name), newline="") as f:
                stored = {}
                for r in csv.DictReader(f):
                    stored.setdefault(r["stage"], set()).add(r["job"])
            for stage, jobs in sorted(stored.items()):
                wanted = expected.get(stage, set())
                if (jobs - wanted) if partial else (jobs != wanted):
                    problems.append(
                        f"docs/results/{name}: stage {stage}: its command gives "
                        f"{len(expected.get(stage, ()))} jobs, {len(jobs & expected.get(stage, set()))} "
                        f"of them among the CSV's {len(jobs)}")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="change nothing; fail if stale")
    parser.add_argument("--cli", help="the stitchlab binary, to validate the cited sweep files")
    args = parser.parse_args()
    problems = regenerate(args.check) + check_citations(args.cli)
    for p in problems:
        print(p, file=sys.stderr)
    if problems and args.check:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
