"""The Python client against a real coordinator and worker: a probe sweep and a tiny study.

Every call's values are compared with the CLI's JSON output of the same coordinator.
Run by ctest as:
  client_test.py STITCHLABD WORKER CLI REPO_ROOT   (PYTHONPATH=build/python, /usr/bin/python3)
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest

import grpc
import numpy as np
import yaml

import stitchlab

STITCHLABD, WORKER, CLI, REPO = sys.argv[1:5]
USER, ADMIN, WORKER_TOKEN = "py-user-token-0123456789", "py-admin-token-0123456789", "py-worker-token-0123456789"


class Coordinator:
    """stitchlabd on a loopback port with a fresh SQLite file, plus one one-thread worker."""

    def __init__(self, directory):
        tokens = os.path.join(directory, "tokens")
        with open(tokens, "w") as f:
            f.write(f"user {USER} alice\nadmin {ADMIN} root\nworker {WORKER_TOKEN} w\n")
        self.log_path = os.path.join(directory, "stitchlabd.log")
        self.log = open(self.log_path, "w")
        self.server = subprocess.Popen(
            [STITCHLABD, "--db", os.path.join(directory, "db.sqlite"), "--tokens", tokens,
             "--listen", "127.0.0.1:0", "--lease-seconds", "10"],
            stdout=self.log, stderr=subprocess.STDOUT)
        self.address = self._await_address()
        self.worker_log = open(os.path.join(directory, "worker.log"), "w")
        self.worker = subprocess.Popen(
            [WORKER, "--coordinator", self.address, "--token", WORKER_TOKEN, "--threads", "1",
             "--name", "py-worker"], stdout=self.worker_log, stderr=subprocess.STDOUT)

    def _await_address(self):
        deadline = time.time() + 30
        while time.time() < deadline:
            with open(self.log_path) as f:
                match = re.search(r"listening on (\S+)", f.read())
            if match:
                return match.group(1)
            if self.server.poll() is not None:
                raise RuntimeError("stitchlabd exited: " + open(self.log_path).read())
            time.sleep(0.1)
        raise RuntimeError("stitchlabd did not report its address")

    def stop(self):
        for process in (self.worker, self.server):
            process.terminate()
            process.wait(timeout=30)
        self.log.close()
        self.worker_log.close()


def cli(coordinator, *args):
    """The CLI's JSON output for `args`."""
    out = subprocess.run([CLI, "--coordinator", coordinator.address, "--token", USER,
                          "--format", "json", *args], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)


def close(a, b):
    """CLI tables print numbers with four decimals."""
    return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=5.1e-5)


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.mkdtemp(prefix="stitchlab-python-")
        cls.coordinator = Coordinator(cls.directory)
        cls.addClassCleanup(cls.coordinator.stop)  # also when setUpClass fails below
        cls.client = stitchlab.Client(cls.coordinator.address, USER)
        # The probe sweep is submitted as a file, the study as a dict read from its YAML.
        cls.probe = cls.client.submit(os.path.join(REPO, "docs/sweeps/probe-demo.yaml"))
        cls.events = list(cls.client.watch(cls.probe["id"], interval_ms=200))
        with open(os.path.join(REPO, "tests/testdata/tiny-study.yaml")) as f:
            study = yaml.safe_load(f)
        study["name"] = "python-tiny-study"
        cls.study = cls.client.submit(study)
        cls.study_end = cls.client.wait(cls.study["id"], interval_ms=500)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()

    def test_submit_reports_the_created_jobs(self):
        self.assertEqual(self.probe["name"], "demo-probe")
        self.assertEqual(self.probe["jobs_created"], 6)
        self.assertEqual(self.probe["jobs_reused"], 0)
        # collect, 2 train, 2 sample, 2 analyze: one collect job is shared by both trials.
        self.assertEqual(self.study["jobs_created"], 7)

    def test_a_resubmitted_sweep_reuses_its_jobs(self):
        again = self.client.submit(os.path.join(REPO, "docs/sweeps/probe-demo.yaml"))
        self.assertEqual((again["jobs_created"], again["jobs_reused"]), (0, 6))
        self.assertNotEqual(again["id"], self.probe["id"])

    def test_watch_streams_progress_until_done(self):
        self.assertGreater(len(self.events), 1)
        last = self.events[-1]
        self.assertTrue(last["done"])
        self.assertEqual((last["succeeded"], last["total"]), (6, 6))
        # Progress arrived while jobs ran: some event saw a running probe job and a count of
        # succeeded jobs that later grew.
        self.assertTrue(any(e["running"] > 0 and e["running_jobs"] for e in self.events))
        succeeded = [e["succeeded"] for e in self.events]
        self.assertEqual(succeeded, sorted(succeeded))
        self.assertLess(succeeded[0], 6)
        self.assertTrue(self.study_end["done"])
        self.assertEqual(self.study_end["succeeded"], self.study_end["total"],
                         self.study_end["failed_jobs"])

    def test_sweeps_equal_the_cli(self):
        ours = self.client.sweeps().set_index("id")
        theirs = cli(self.coordinator, "sweep", "list")
        self.assertEqual(sorted(ours.index), sorted(row["id"] for row in theirs))
        for row in theirs:
            mine = ours.loc[row["id"]]
            for column in ("name", "jobs", "succeeded", "failed", "running", "waiting", "done"):
                self.assertEqual(mine[column], row[column], column)

    def test_spec_equals_the_cli(self):
        for row in cli(self.coordinator, "sweep", "list"):
            ours = self.client.spec(row["id"])
            theirs = cli(self.coordinator, "sweep", "spec", str(row["id"]))
            for key in ("name", "source", "source_path"):
                self.assertEqual(ours[key], theirs.get(key, ""), key)
            self.assertEqual(ours["overrides"], theirs.get("overrides", []))
            self.assertIn(ours["name"], ours["source"])  # the file as YAML, or a dict as JSON

    def assert_results_equal_the_cli(self, sweep, filter=None):
        ours = self.client.results(sweep, filter=filter)
        args = ["results", str(sweep)] + (["--filter", filter] if filter else [])
        theirs = cli(self.coordinator, *args)
        self.assertEqual(len(ours), len(theirs))
        self.assertEqual(list(ours.columns), list(theirs[0].keys()) if theirs else [])
        ours = ours.sort_values(["trial", "stage"]).reset_index(drop=True)
        theirs = sorted(theirs, key=lambda r: (r["trial"], r["stage"]))
        for mine, row in zip(ours.to_dict("records"), theirs):
            for column, value in row.items():
                if isinstance(value, str) and value == "":
                    self.assertTrue(mine[column] is None or
                                    (isinstance(mine[column], float) and
                                     math.isnan(mine[column])), column)
                elif isinstance(mine[column], float):
                    self.assertTrue(close(mine[column], value), (column, mine[column], value))
                else:
                    self.assertEqual(str(mine[column]), str(value), column)
        return ours

    def test_results_equal_the_cli(self):
        probe = self.assert_results_equal_the_cli(self.probe["id"])
        self.assertEqual(sorted(probe["probe.seed"]), ["1", "2", "3", "4", "5", "6"])
        study = self.assert_results_equal_the_cli("python-tiny-study")
        self.assertIn("novelty_rate", study.columns)
        sample = study[study["stage"] == "sample"]
        self.assertEqual(len(sample), 2)
        self.assertTrue(((sample["novelty_rate"] >= 0) & (sample["novelty_rate"] <= 1)).all())
        self.assertTrue((sample["samples"] == 20).all())

    def test_a_filter_narrows_the_results_as_the_cli_does(self):
        everything = self.client.results("python-tiny-study")
        narrowed = self.assert_results_equal_the_cli("python-tiny-study", "stage == sample")
        self.assertLess(len(narrowed), len(everything))
        self.assertEqual(set(narrowed["stage"]), {"sample"})
        with self.assertRaises(stitchlab.StitchlabError) as error:
            self.client.results("python-tiny-study", filter="stage ~~ sample")
        self.assertEqual(error.exception.code, grpc.StatusCode.INVALID_ARGUMENT)

    def test_jobs_equal_the_cli(self):
        ours = self.client.jobs("python-tiny-study").set_index("id")
        theirs = cli(self.coordinator, "jobs", "list", "--sweep", "python-tiny-study")
        self.assertEqual(sorted(ours.index), sorted(row["id"] for row in theirs))
        for row in theirs:
            mine = ours.loc[row["id"]]
            self.assertEqual(mine["kind"], row["kind"])
            self.assertEqual(mine["state"], row["state"])
            self.assertEqual(f"{mine['attempt']}/{mine['max_attempts']}", row["attempt"])
            self.assertEqual(mine["priority"], row["priority"])
            self.assertEqual(mine["error"], row["error"])
        succeeded = self.client.jobs("python-tiny-study", state="succeeded")
        self.assertEqual(len(succeeded), len(ours))
        with self.assertRaises(stitchlab.StitchlabError) as error:
            self.client.jobs(state="finished")
        self.assertIn("state", error.exception.details)

    def test_metrics_equal_the_cli(self):
        jobs = self.client.jobs("python-tiny-study")
        train = jobs[jobs["kind"] == "train"]["id"].iloc[0]
        ours = self.client.metrics(train)
        theirs = cli(self.coordinator, "metrics", train)
        self.assertGreater(len(ours), 0)
        self.assertEqual(len(ours), len(theirs))
        for mine, row in zip(ours.to_dict("records"), theirs):
            self.assertEqual((mine["key"], mine["step"]), (row["key"], row["step"]))
            self.assertTrue(close(mine["value"], row["value"]))
        loss = self.client.metrics(train, key="loss")
        self.assertEqual(set(loss["key"]), {"loss"})

    def test_describe_names_outputs_and_events(self):
        jobs = self.client.jobs("python-tiny-study")
        collect = jobs[jobs["kind"] == "collect"]["id"].iloc[0]
        job = self.client.job(collect[:12])
        self.assertEqual(job["id"], collect)
        self.assertEqual(job["spec"]["collect"]["collect"]["count"], 12)
        self.assertEqual([e["to"] for e in job["events"]][-1], "succeeded")
        self.assertIn("dataset", job["outputs"])

    def test_blob_and_dataset_equal_the_cli_export(self):
        jobs = self.client.jobs("python-tiny-study")
        digest = jobs[jobs["kind"] == "collect"]["outputs"].iloc[0]["dataset"]
        path = os.path.join(self.directory, "blob.bin")
        subprocess.run([CLI, "--coordinator", self.coordinator.address, "--token", USER, "blob",
                        "get", digest, "--output", path], check=True, capture_output=True)
        with open(path, "rb") as f:
            self.assertEqual(self.client.blob(digest), f.read())
        npz = os.path.join(self.directory, "dataset.npz")
        subprocess.run([CLI, "--coordinator", self.coordinator.address, "--token", USER,
                        "dataset", "export", digest, "--output", npz], check=True,
                       capture_output=True)
        exported = np.load(npz)
        ours = self.client.dataset(digest)
        self.assertEqual(sorted(ours), sorted(exported.files))
        for name in exported.files:
            self.assertEqual(ours[name].dtype, exported[name].dtype, name)
            np.testing.assert_array_equal(ours[name], exported[name], err_msg=name)
        self.assertEqual(ours["states"].shape[0], 12)
        with self.assertRaises(stitchlab.StitchlabError) as error:
            self.client.blob("0" * 64)
        self.assertEqual(error.exception.code, grpc.StatusCode.NOT_FOUND)

    def test_workers_equal_the_cli(self):
        ours = self.client.workers()
        theirs = cli(self.coordinator, "workers")
        self.assertEqual(list(ours["id"]), [row["id"] for row in theirs])
        self.assertEqual(list(ours["name"]), ["py-worker"])
        self.assertEqual(int(ours["threads"].iloc[0]), 1)

    def test_bad_input_is_an_error_naming_the_field(self):
        with self.assertRaises(stitchlab.StitchlabError) as error:
            self.client.submit({"name": "bad", "stages": {"train": {
                "kind": "train", "model": {"architecture": "transformer-xl"}}}})
        self.assertEqual(error.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("architecture", error.exception.details)
        self.assertIn("<dict>", error.exception.details)
        names = set(self.client.sweeps()["name"])
        self.assertNotIn("bad", names)

    def test_priority_moves_only_waiting_jobs_and_names_a_bad_value(self):
        # Every job of the finished study keeps its priority.
        self.assertEqual(self.client.set_priority("python-tiny-study", 5), 0)
        with self.assertRaises(stitchlab.StitchlabError) as error:
            self.client.set_priority("python-tiny-study", 5000)
        self.assertEqual(error.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("priority: must be in [-1000, 1000]", error.exception.details)

    def test_tokens_are_checked(self):
        with stitchlab.Client(self.coordinator.address, "wrong-token") as wrong:
            with self.assertRaises(stitchlab.StitchlabError) as error:
                wrong.sweeps()
            self.assertEqual(error.exception.code, grpc.StatusCode.UNAUTHENTICATED)
        with stitchlab.Client(self.coordinator.address, WORKER_TOKEN) as worker:
            with self.assertRaises(stitchlab.StitchlabError) as error:
                worker.sweeps()
            self.assertEqual(error.exception.code, grpc.StatusCode.PERMISSION_DENIED)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
