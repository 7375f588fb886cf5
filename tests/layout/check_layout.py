"""Checks the layout against the build's own target graph (docs/architecture.md, "The targets").

Configures a scratch build of the checkout, reads the target graph from `cmake --graphviz` (link
edges, imported libraries included) and every target's folder from CMake's file API, and fails
when:
  - a file includes a header of a target outside its own target's link closure;
  - a forbidden dependency appears (FORBIDDEN below), or targets form a cycle;
  - a product file has more than 500 lines;
  - find_package(Torch) appears more than once;
  - docs/architecture.md's target list misses a target or names one that does not exist.

  check_layout.py REPO_ROOT [CMAKE]
"""

import glob
import json
import os
import re
import subprocess
import sys
import tempfile

REPO = os.path.abspath(sys.argv[1])
CMAKE = sys.argv[2] if len(sys.argv) > 2 else "cmake"
MAX_LINES = 500

LIBTORCH = re.compile(r"(^|/)(lib)?(torch|c10)[^/]*$")
GRPC = re.compile(r"(^gRPC::|grpc)")
SQLITE = re.compile(r"(?i)sqlite")

# (folder of the depending target, what it must not reach, why). Folders match by prefix.
FORBIDDEN = [
    ("server", "libtorch", "the coordinator runs no models"),
    ("server", "folder:worker", "the coordinator does not link the worker"),
    ("client", "folder:storage", "the client reaches stored data only over gRPC"),
    ("client", "libtorch", "the client runs no models"),
    ("sim", "grpc", "the tasks know nothing of the service"),
    ("sim", "sqlite", "the tasks know nothing of storage"),
    ("sim", "libtorch", "the tasks know nothing of the planners"),
    ("worker/planner", "grpc", "the planner library is plain C++ on LibTorch"),
    ("worker/planner", "sqlite", "the planner library is plain C++ on LibTorch"),
    ("storage", "grpc", "storage persists messages and never speaks gRPC"),
    ("worker", "folder:client", "the worker does not link the client"),
]

errors = []


def configure(build):
    query = os.path.join(build, ".cmake", "api", "v1", "query")
    os.makedirs(query)
    open(os.path.join(query, "codemodel-v2"), "w").close()
    subprocess.run([CMAKE, "-S", REPO, "-B", build, "-G", "Ninja", "-DSTITCHLAB_BUILD_TESTS=OFF",
                    "--graphviz=" + os.path.join(build, "targets.dot")],
                   check=True, stdout=subprocess.DEVNULL)


def read_graph(build):
    """Nodes (label) and link edges (from label → to label) of the graphviz output."""
    labels, edges = {}, []
    with open(os.path.join(build, "targets.dot")) as f:
        for line in f:
            node = re.match(r'\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', line)
            if node:
                labels[node.group(1)] = node.group(2)
            edge = re.match(r'\s*"(node\d+)"\s*->\s*"(node\d+)"', line)
            if edge:
                edges.append((edge.group(1), edge.group(2)))
    graph = {label: set() for label in labels.values()}
    for a, b in edges:
        graph[labels[a]].add(labels[b])
    return graph


def read_targets(build):
    """Our targets: name → (folder relative to the repo, type)."""
    reply = os.path.join(build, ".cmake", "api", "v1", "reply")
    index = sorted(glob.glob(os.path.join(reply, "index-*.json")))[-1]
    with open(index) as f:
        objects = json.load(f)["objects"]
    codemodel = next(o for o in objects if o["kind"] == "codemodel")
    with open(os.path.join(reply, codemodel["jsonFile"])) as f:
        model = json.load(f)
    targets, sources = {}, {}
    for entry in model["configurations"][0]["targets"]:
        with open(os.path.join(reply, entry["jsonFile"])) as f:
            target = json.load(f)
        if target["type"] in ("STATIC_LIBRARY", "SHARED_LIBRARY", "EXECUTABLE"):
            targets[target["name"]] = (target["paths"]["source"], target["type"])
            if target["type"] == "EXECUTABLE":
                for source in target.get("sources", []):
                    sources[source["path"]] = target["name"]
    return targets, sources


def closure(graph, start):
    seen, stack = set(), [start]
    while stack:
        for nxt in graph.get(stack.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                stack.append(nxt)
    return seen


def owner_of(path, folders, executables):
    """The target owning a repository file: the executable it is a source of, else the library
    whose folder is the longest prefix of the file's."""
    if path in executables:
        return executables[path]
    directory = os.path.dirname(path)
    best = None
    for name, folder in folders.items():
        if directory == folder or directory.startswith(folder + "/"):
            if best is None or len(folder) > len(folders[best]):
                best = name
    return best


def check_includes(targets, executables, graph):
    folders = {name: folder for name, (folder, kind) in targets.items() if kind != "EXECUTABLE"}
    # Headers of a folder that only holds an executable (bench/) belong to that executable.
    lone = {folder: name for name, (folder, kind) in targets.items()
            if kind == "EXECUTABLE" and folder not in folders.values()}
    generated = {"stitchlab/v1/service.grpc.pb.h": "stitchlab_rpc"}
    for path in sorted(glob.glob(os.path.join(REPO, "**", "*.[ch]*"), recursive=True)):
        rel = os.path.relpath(path, REPO)
        if not re.search(r"\.(h|cc)$", rel) or rel.startswith(("build", "tests/", "fuzz/")):
            continue
        me = owner_of(rel, folders, executables) or lone.get(os.path.dirname(rel))
        if me is None:
            errors.append(f"{rel}: no target owns its folder")
            continue
        allowed = closure(graph, me) | {me}
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                m = re.match(r'#include "([^"]+)"', line)
                if not m:
                    continue
                header = m.group(1)
                if header in generated:
                    them = generated[header]
                elif header.startswith("stitchlab/v1/"):
                    them = "stitchlab_proto"
                elif os.path.exists(os.path.join(REPO, header)):
                    them = owner_of(header, folders, {})
                else:
                    continue  # a third-party or build-local header
                if them is not None and them not in allowed:
                    errors.append(f"{rel}:{number}: includes {header} of {them}, which {me} "
                                  f"does not link")


def check_forbidden(targets, graph):
    for name, (folder, kind) in sorted(targets.items()):
        reach = closure(graph, name)
        for prefix, what, why in FORBIDDEN:
            if not (folder == prefix or folder.startswith(prefix + "/")):
                continue
            if what.startswith("folder:"):
                bad = [t for t in reach if t in targets and
                       (targets[t][0] + "/").startswith(what[7:] + "/")]
            else:
                pattern = {"libtorch": LIBTORCH, "grpc": GRPC, "sqlite": SQLITE}[what]
                bad = [t for t in reach if pattern.search(t) or
                       (what == "grpc" and t == "stitchlab_rpc")]
            if bad:
                errors.append(f"{name} ({folder}) reaches {', '.join(sorted(bad))}: {why}")


def check_cycles(targets, graph):
    for name in sorted(targets):
        if name in closure(graph, name):
            errors.append(f"{name} is in a dependency cycle")


def check_sizes():
    for path in glob.glob(os.path.join(REPO, "**", "*.*"), recursive=True):
        rel = os.path.relpath(path, REPO)
        if rel.startswith(("build", "tests/", "docs/")) or not re.search(r"\.(h|cc|py)$", rel):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = sum(1 for _ in f)
        if lines > MAX_LINES:
            errors.append(f"{rel}: {lines} lines (more than {MAX_LINES})")


def check_torch_found_once():
    found = []
    for path in glob.glob(os.path.join(REPO, "**", "CMakeLists.txt"), recursive=True) + \
            glob.glob(os.path.join(REPO, "**", "*.cmake"), recursive=True):
        rel = os.path.relpath(path, REPO)
        if rel.startswith("build"):
            continue
        with open(path) as f:
            found += [rel for line in f if line.strip().startswith("find_package(Torch")]
    if len(found) != 1:
        errors.append(f"find_package(Torch) appears {len(found)} times: {', '.join(found)}")


def check_architecture_doc(targets):
    with open(os.path.join(REPO, "docs", "architecture.md"), encoding="utf-8") as f:
        text = f.read()
    section = text.split("\n## ", 2)[1] if "\n## " in text else ""
    if not section.startswith("The targets"):
        errors.append("docs/architecture.md: its first section must be 'The targets'")
        return
    listed = set(re.findall(r"^\| `([A-Za-z0-9_-]+)` \|", section, re.M))
    ours = {t for t, (folder, kind) in targets.items() if kind != "EXECUTABLE" or
            not folder.startswith(("tests", "fuzz"))}
    for missing in sorted(ours - listed):
        errors.append(f"docs/architecture.md: 'The targets' lacks {missing}")
    for extra in sorted(listed - ours):
        errors.append(f"docs/architecture.md: 'The targets' names {extra}, which is no target")


def main():
    with tempfile.TemporaryDirectory(prefix="stitchlab-layout-") as build:
        configure(build)
        graph = read_graph(build)
        targets, executables = read_targets(build)
    check_includes(targets, executables, graph)
    check_forbidden(targets, graph)
    check_cycles(targets, graph)
    check_sizes()
    check_torch_found_once()
    check_architecture_doc(targets)
    for error in errors:
        print("layout:", error)
    print(f"layout: {len(targets)} targets, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
