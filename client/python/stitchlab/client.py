"""The coordinator's UserService, wrapped for notebooks.

Tables come back as pandas DataFrames with the columns of the matching CLI listing
(`stitchlab --format json ...`), but with typed values: numbers are floats or ints, not text
rounded to four decimals. Errors the server reports are raised as StitchlabError carrying its
gRPC status code and message.
"""

import hashlib
import json
import os

import grpc
import numpy as np
import pandas as pd
from google.protobuf import message

from stitchlab.v1 import dataset_pb2, job_pb2, service_pb2, service_pb2_grpc


class StitchlabError(Exception):
    """A call the coordinator refused or could not answer.

    `code` is the grpc.StatusCode (e.g. grpc.StatusCode.INVALID_ARGUMENT), `details` the
    server's message, which names the offending field for bad input."""

    def __init__(self, code, details):
        super().__init__(f"{code.name}: {details}")
        self.code = code
        self.details = details


def _short(enum_type, number):
    """JOB_STATE_SUCCEEDED -> 'succeeded', as the CLI names states and kinds."""
    name = enum_type.Name(number)
    prefix = enum_type.DESCRIPTOR.name
    # JobState -> JOB_STATE_
    snake = "".join("_" + c if c.isupper() else c.upper() for c in prefix).lstrip("_")
    return name[len(snake) + 1:].lower() if name.startswith(snake + "_") else name.lower()


def _state_number(state):
    if state is None:
        return job_pb2.JOB_STATE_UNSPECIFIED
    try:
        return job_pb2.JobState.Value("JOB_STATE_" + state.upper())
    except ValueError:
        names = ", ".join(_short(job_pb2.JobState, v) for v in job_pb2.JobState.values()[1:])
        raise StitchlabError(grpc.StatusCode.INVALID_ARGUMENT,
                             f"state: '{state}' is not one of {names}") from None


class Client:
    """A connection to one coordinator.

    address: "HOST:PORT"; token: a bearer token of role user or admin; tls_ca: path of the PEM
    CA that signed the coordinator's certificate (TLS), or None for plain loopback.
    timeout: seconds per unary call."""

    def __init__(self, address, token, tls_ca=None, timeout=60.0):
        if tls_ca is None:
            self._channel = grpc.insecure_channel(address)
        else:
            with open(tls_ca, "rb") as f:
                credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
            self._channel = grpc.secure_channel(address, credentials)
        self._stub = service_pb2_grpc.UserServiceStub(self._channel)
        self._metadata = (("authorization", f"Bearer {token}"),)
        self._timeout = timeout

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, method, request, timeout=None):
        try:
            return getattr(self._stub, method)(request, metadata=self._metadata,
                                               timeout=timeout or self._timeout)
        except grpc.RpcError as e:
            raise StitchlabError(e.code(), e.details()) from None

    def _stream(self, method, request, timeout=None):
        try:
            yield from getattr(self._stub, method)(request, metadata=self._metadata,
                                                   timeout=timeout)
        except grpc.RpcError as e:
            raise StitchlabError(e.code(), e.details()) from None

    # Sweeps ---------------------------------------------------------------------------------

    def sweeps(self, limit=0):
        """The newest sweeps: id, name, jobs, succeeded, failed, running, waiting, done
        ('yes', 'no' or 'cancelled'), created (UTC timestamp)."""
        response = self._call("ListSweeps", service_pb2.ListSweepsRequest(limit=limit))
        rows = []
        for s in response.sweeps:
            c = s.counts
            rows.append({
                "id": s.id, "name": s.name, "jobs": c.total, "succeeded": c.succeeded,
                "failed": c.failed, "running": c.leased, "waiting": c.ready + c.pending,
                "done": "cancelled" if s.cancelled else ("yes" if s.done else "no"),
                "created": pd.Timestamp(s.created_unix_ms, unit="ms", tz="UTC"),
            })
        columns = ["id", "name", "jobs", "succeeded", "failed", "running", "waiting", "done",
                   "created"]
        return pd.DataFrame(rows, columns=columns)

    def submit(self, path_or_dict):
        """Submits a sweep file (a path) or its content (a dict shaped like the YAML, see
        docs/sweep-files.md). The coordinator expands it as `stitchlab sweep submit` does and
        deduplicates jobs already stored. Returns {'id', 'name', 'jobs_created', 'jobs_reused'}."""
        if isinstance(path_or_dict, dict):
            text, origin = json.dumps(path_or_dict), "<dict>"
        else:
            path = os.fspath(path_or_dict)
            with open(path, encoding="utf-8") as f:
                text, origin = f.read(), path
        request = service_pb2.SubmitSweepRequest(sweep_file_text=text, sweep_file_origin=origin)
        response = self._call("SubmitSweep", request)
        return {"id": response.sweep.id, "name": response.sweep.name,
                "jobs_created": response.jobs_created, "jobs_reused": response.jobs_reused}

    def status(self, sweep):
        """A sweep's counts, ETA and running jobs, as one event of watch()."""
        request = service_pb2.GetSweepStatusRequest(sweep=service_pb2.SweepRef(ref=str(sweep)))
        return _status_event(self._call("GetSweepStatus", request))

    def spec(self, sweep):
        """The sweep as submitted: {"name", "source" (the file's text), "source_path",
        "overrides" (its --set PATH=VALUE list)}, as `stitchlab sweep spec` prints it."""
        request = service_pb2.GetSweepSpecRequest(sweep=service_pb2.SweepRef(ref=str(sweep)))
        spec = self._call("GetSweepSpec", request)
        return {"name": spec.name, "source": spec.source, "source_path": spec.source_path,
                "overrides": list(spec.overrides)}

    def watch(self, sweep, interval_ms=1000):
        """Yields progress events until every job of the sweep reached a final state:
        {'id', 'name', 'total', 'succeeded', 'failed', 'cancelled', 'running', 'waiting',
        'done', 'eta_seconds', 'running_jobs': [{'id', 'kind', 'step', 'total_steps', 'loss',
        'eta_seconds'}], 'failed_jobs': [{'id', 'kind', 'error'}]}."""
        request = service_pb2.WatchSweepRequest(sweep=service_pb2.SweepRef(ref=str(sweep)),
                                                interval_ms=interval_ms)
        for status in self._stream("WatchSweep", request):
            yield _status_event(status)

    def wait(self, sweep, interval_ms=1000):
        """Blocks until the sweep is done; returns its last event."""
        last = None
        for last in self.watch(sweep, interval_ms):
            pass
        return last

    def cancel(self, sweep):
        """Cancels a sweep's unfinished jobs; returns how many."""
        request = service_pb2.CancelSweepRequest(sweep=service_pb2.SweepRef(ref=str(sweep)))
        return self._call("CancelSweep", request).jobs_cancelled

    def set_priority(self, sweep, priority):
        """Sets the priority of a sweep's waiting jobs (higher leases first; running and
        finished jobs keep theirs); returns how many changed."""
        request = service_pb2.SetSweepPriorityRequest(
            sweep=service_pb2.SweepRef(ref=str(sweep)), priority=priority)
        return self._call("SetSweepPriority", request).jobs_updated

    # Jobs -----------------------------------------------------------------------------------

    def jobs(self, sweep=None, state=None, limit=0):
        """Jobs of one sweep (id or name) or of all: id, kind, state, attempt, max_attempts,
        priority, worker, step, total_steps, loss, updated (UTC), error, outputs (name →
        digest)."""
        request = service_pb2.ListJobsRequest(
            sweep=service_pb2.SweepRef(ref="" if sweep is None else str(sweep)),
            state=_state_number(state), limit=limit)
        rows = []
        for j in self._call("ListJobs", request).jobs:
            rows.append({
                "id": j.id, "kind": _short(job_pb2.JobKind, j.kind),
                "state": _short(job_pb2.JobState, j.state), "attempt": j.attempt,
                "max_attempts": j.max_attempts, "priority": j.priority,
                "worker": j.lease.worker_id if j.state == job_pb2.JOB_STATE_LEASED else "",
                "step": j.progress.step, "total_steps": j.progress.total_steps,
                "loss": j.progress.loss,
                "updated": pd.Timestamp(j.updated_unix_ms, unit="ms", tz="UTC"),
                "error": j.error, "outputs": dict(j.outputs),
            })
        columns = ["id", "kind", "state", "attempt", "max_attempts", "priority", "worker", "step",
                   "total_steps", "loss", "updated", "error", "outputs"]
        return pd.DataFrame(rows, columns=columns)

    def job(self, job_id):
        """One job (id or unique prefix): {'id', 'kind', 'state', 'spec' (dict), 'outputs',
        'result' (value name → number), 'events' [{'unix_ms', 'from', 'to', 'attempt',
        'detail'}], 'metric_keys'}."""
        from google.protobuf import json_format
        response = self._call("DescribeJob", service_pb2.DescribeJobRequest(job_id=job_id))
        j = response.job
        return {
            "id": j.id, "kind": _short(job_pb2.JobKind, j.kind),
            "state": _short(job_pb2.JobState, j.state),
            "spec": json_format.MessageToDict(j.spec, preserving_proto_field_name=True),
            "outputs": dict(j.outputs), "result": dict(response.result.values),
            "events": [{"unix_ms": e.unix_ms, "from": _short(job_pb2.JobState, e.from_state),
                        "to": _short(job_pb2.JobState, e.to_state), "attempt": e.attempt,
                        "detail": e.detail} for e in response.events],
            "metric_keys": list(response.metric_keys),
        }

    def metrics(self, job, key=None):
        """A job's metric series: key, step, value (all keys, or only `key`)."""
        request = service_pb2.GetMetricsRequest(job_id=job, key=key or "")
        points = self._call("GetMetrics", request).points
        return pd.DataFrame({"key": [p.key for p in points],
                             "step": np.array([p.step for p in points], dtype=np.int64),
                             "value": np.array([p.value for p in points], dtype=np.float64)})

    # Results --------------------------------------------------------------------------------

    def results(self, sweep, filter=None):
        """The result table of a sweep: one row per stage job that reports values, columns
        trial, stage, job, state, then every varied parameter (text, as in the sweep file),
        then every result value (float; NaN where a row lacks it). `filter` uses the grammar
        of `stitchlab results --filter` ("train.model.architecture == eqnet, novelty > 0.5")
        and is applied by the coordinator."""
        request = service_pb2.QueryResultsRequest(sweep=service_pb2.SweepRef(ref=str(sweep)),
                                                  filter=filter or "")
        rows = self._call("QueryResults", request).rows
        params = sorted({k for r in rows for k in r.params})
        values = sorted({k for r in rows for k in r.values})
        table = {"trial": [r.trial_index for r in rows], "stage": [r.stage for r in rows],
                 "job": [r.job_id for r in rows],
                 "state": [_short(job_pb2.JobState, r.state) for r in rows]}
        for p in params:
            table[p] = [r.params.get(p) for r in rows]
        for v in values:
            table[v] = np.array([r.values[v] if v in r.values else np.nan for r in rows],
                                dtype=np.float64)
        return pd.DataFrame(table, columns=["trial", "stage", "job", "state"] + params + values)

    # Blobs and datasets ---------------------------------------------------------------------

    def blob(self, digest):
        """A stored blob's bytes, verified against its SHA-256 digest."""
        chunks, size = [], None
        request = service_pb2.GetBlobRequest(digest=digest)
        for chunk in self._stream("GetBlob", request, timeout=max(self._timeout, 600)):
            if size is None:
                size = chunk.total_size
            chunks.append(chunk.data)
        data = b"".join(chunks)
        if size is not None and len(data) != size:
            raise StitchlabError(grpc.StatusCode.DATA_LOSS,
                                 f"blob {digest}: {len(data)} bytes received, {size} announced")
        actual = hashlib.sha256(data).hexdigest()
        if actual != digest:
            raise StitchlabError(grpc.StatusCode.DATA_LOSS,
                                 f"blob {digest}: content hashes to {actual}")
        return data

    def dataset(self, digest):
        """A collect job's dataset (its 'dataset' output) as the arrays `stitchlab dataset
        export` writes: states float32 [n, max_len, state_dim] (padded with each trajectory's
        last state), lengths int32 [n], succeeded bool [n], primitives bool [n, universe],
        start and goal int32 [n]."""
        data = self.blob(digest)  # its own errors keep their codes
        dataset = dataset_pb2.Dataset()
        try:
            dataset.ParseFromString(data)
        except message.DecodeError as e:
            raise StitchlabError(grpc.StatusCode.DATA_LOSS,
                                 f"blob {digest}: not a dataset ({e})") from None
        return _dataset_arrays(dataset, digest)

    def workers(self):
        """Registered workers: id, name, host, threads, jobs_done, current_job, last_seen."""
        response = self._call("ListWorkers", service_pb2.ListWorkersRequest())
        rows = [{"id": w.id, "name": w.name, "host": w.host, "threads": w.threads,
                 "jobs_done": w.jobs_done, "current_job": w.current_job,
                 "last_seen": pd.Timestamp(w.last_seen_unix_ms, unit="ms", tz="UTC")}
                for w in response.workers]
        return pd.DataFrame(rows, columns=["id", "name", "host", "threads", "jobs_done",
                                           "current_job", "last_seen"])


def _status_event(status):
    c = status.sweep.counts
    return {
        "id": status.sweep.id, "name": status.sweep.name, "total": c.total,
        "succeeded": c.succeeded, "failed": c.failed, "cancelled": c.cancelled,
        "running": c.leased, "waiting": c.ready + c.pending, "done": status.sweep.done,
        "eta_seconds": status.eta_seconds,
        "running_jobs": [{"id": j.id, "kind": _short(job_pb2.JobKind, j.kind),
                          "step": j.progress.step, "total_steps": j.progress.total_steps,
                          "loss": j.progress.loss, "eta_seconds": j.progress.eta_seconds}
                         for j in status.active_jobs],
        "failed_jobs": [{"id": j.id, "kind": _short(job_pb2.JobKind, j.kind), "error": j.error}
                        for j in status.failed_jobs],
    }


def _dataset_arrays(dataset, digest):
    d, n, universe = dataset.state_dim, len(dataset.trajectories), dataset.primitive_universe
    if d <= 0:
        raise StitchlabError(grpc.StatusCode.DATA_LOSS, f"blob {digest}: state_dim {d}")
    max_len = max((t.length for t in dataset.trajectories), default=0)
    states = np.zeros((n, max_len, d), dtype=np.float32)
    primitives = np.zeros((n, universe), dtype=bool)
    for i, t in enumerate(dataset.trajectories):
        if t.length <= 0 or len(t.states) != t.length * d:
            raise StitchlabError(
                grpc.StatusCode.DATA_LOSS,
                f"blob {digest}: trajectories[{i}].states: {len(t.states)} floats, expected "
                f"length {t.length} × state_dim {d}")
        x = np.asarray(t.states, dtype=np.float32).reshape(t.length, d)
        states[i, :t.length] = x
        states[i, t.length:] = x[-1]
        ids = np.asarray(t.primitives, dtype=np.int64)
        if ids.size and (ids.min() < 0 or ids.max() >= universe):
            raise StitchlabError(grpc.StatusCode.DATA_LOSS,
                                 f"blob {digest}: trajectories[{i}].primitives outside "
                                 f"[0, {universe})")
        primitives[i, ids] = True
    ts = dataset.trajectories
    return {
        "states": states,
        "lengths": np.array([t.length for t in ts], dtype=np.int32),
        "succeeded": np.array([t.succeeded for t in ts], dtype=bool),
        "primitives": primitives,
        "start": np.array([t.start for t in ts], dtype=np.int32),
        "goal": np.array([t.goal for t in ts], dtype=np.int32),
    }
