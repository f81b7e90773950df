"""Jobs, studies and calibrations as the service shows them, with wait() and their results."""
import json
import os
import tempfile
import time
from collections.abc import Mapping

import numpy as np

from .errors import ApiError, WaitTimeout
from .progress import ProgressBar

FINISHED = ("succeeded", "failed", "cancelled")


class Curve(Mapping):
    """The stress-strain curve: column name -> numpy array (SI: strain [-], stress [Pa],
    time [s], ...), with `units` (column -> unit) and `job_id`."""

    def __init__(self, answer):
        self.job_id = answer.get("job_id")
        units = answer.get("units") or []
        # The service lists units beside the columns, in the same order.
        self.units = dict(units) if isinstance(units, dict) else dict(zip(answer.get("columns") or [], units))
        data = answer.get("data") or {}
        self._columns = {k: np.asarray(v, dtype=float) for k, v in data.items()}

    def __getitem__(self, key):
        return self._columns[key]

    def __iter__(self):
        return iter(self._columns)

    def __len__(self):
        return len(self._columns)

    def __repr__(self):
        n = len(next(iter(self._columns.values()))) if self._columns else 0
        return f"Curve(job {self.job_id}, {n} points, columns {list(self._columns)})"


def _field(name, doc=None):
    """A read-only attribute that is the resource's JSON field `name` (None when absent)."""
    return property(lambda self: self.data.get(name), doc=doc)


class _Resource:
    """Something the service runs: `data` is its last JSON; refresh() reads it again."""
    _path = ""
    _events = ""

    def __init__(self, client, data):
        self._client = client
        self.data = data

    @property
    def id(self):
        return self.data["id"]

    status = _field("status")

    @property
    def finished(self):
        return self.status in FINISHED

    @property
    def fraction(self):
        return (self.data.get("progress") or {}).get("fraction", 0.0) or 0.0

    def refresh(self):
        self.data = self._client._http.json("GET", f"{self._path}/{self.id}")
        return self

    def cancel(self):
        self.data = self._client._http.json("DELETE", f"{self._path}/{self.id}")
        return self

    def _progress_text(self):
        return self.status or ""

    def _absorb(self, event, data):
        """Takes in one event; True when `data` (and the bar) changed."""
        self.refresh()
        return True

    def wait(self, progress=None, timeout=None):
        """Follows /api/v1/events until finished (polling while the stream is down) and
        returns self. `progress`: True/False to draw a bar on stderr or not (default: when
        stderr is a terminal), or a stream to draw it on. Raises WaitTimeout after `timeout`
        seconds."""
        deadline = None if timeout is None else time.monotonic() + timeout
        label = f"{type(self).__name__.lower()} {self.id}"
        if hasattr(progress, "write"):
            bar = ProgressBar(label, enabled=True, stream=progress)
        else:
            bar = ProgressBar(label, enabled=progress)
        last_refresh = 0.0
        try:
            while True:
                self.refresh()
                last_refresh = time.monotonic()
                bar.update(self.fraction, self._progress_text(), force=True)
                if self.finished:
                    return self
                _check(deadline, label)
                try:
                    read_timeout = 20.0 if deadline is None else max(0.5, min(20.0, deadline - time.monotonic()))
                    for event, text, _ in self._client._http.events(
                            f"/api/v1/events?{self._events}={self.id}", timeout=read_timeout):
                        try:
                            payload = json.loads(text)
                        except ValueError:
                            continue
                        # A study's own record changes with each job; read it at most twice a second.
                        if time.monotonic() - last_refresh > 0.5 or event != "progress":
                            if self._absorb(event, payload):
                                last_refresh = time.monotonic()
                        bar.update(self.fraction, self._progress_text())
                        if self.finished:
                            self.refresh()
                            bar.update(self.fraction, self._progress_text(), force=True)
                            return self
                        _check(deadline, label)
                except (OSError, ApiError):
                    time.sleep(0.5)  # the stream broke (a restarting service): poll, then follow again
        finally:
            bar.close()

    def __repr__(self):
        return f"{type(self).__name__}({self.id}, {self.status})"


def _check(deadline, label):
    if deadline is not None and time.monotonic() > deadline:
        raise WaitTimeout(f"{label} has not finished in time")


class Job(_Resource):
    _path = "/api/v1/jobs"
    _events = "job"

    summary = _field("summary")

    params = _field("params")

    def _progress_text(self):
        p = self.data.get("progress") or {}
        text = self.status or ""
        if self.status == "running":
            text += f", {p.get('stress_mpa', 0):.3f} MPa, eta {p.get('eta_s', 0):.0f} s"
        return text

    def _absorb(self, event, data):
        if data.get("id") != self.id:
            return False
        self.data["status"] = data.get("status", self.status)
        if "progress" in data:
            self.data["progress"] = data["progress"]
        return True

    @property
    def purged(self):
        """True once the job's result files were purged (the record and summary stay)."""
        return bool(self.data.get("purged"))

    def purge(self):
        """Deletes this finished job's result files (DELETE ...?purge=true); the job stays,
        `purged`, with its summary."""
        self.data = self._client.purge(self.id).data
        return self

    resumed_from_step = _field(
        "resumed_from_step", "The step its latest run continued from a checkpoint (None: never resumed).")

    def continue_to(self, max_strain_percent=None, stop_stress_fraction=None, keep_final_state=False):
        """A new job that takes this finished one (submitted with keep_final_state) to a later
        end; its result equals one run to that end."""
        body = {}
        if max_strain_percent is not None:
            body["max_strain_percent"] = max_strain_percent
        if stop_stress_fraction is not None:
            body["stop_stress_fraction"] = stop_stress_fraction
        if keep_final_state:
            body["keep_final_state"] = True
        return Job(self._client, self._client._http.json("POST", f"{self._path}/{self.id}/continue", body))

    def curve(self):
        """The stress-strain curve as numpy arrays (`strain`, `stress`, ...); see Curve."""
        return Curve(self._client._http.json("GET", f"{self._path}/{self.id}/curve"))

    def breaks(self, min_strain_percent=None, max_strain_percent=None):
        query = []
        if min_strain_percent is not None:
            query.append(f"min_strain={min_strain_percent}")
        if max_strain_percent is not None:
            query.append(f"max_strain={max_strain_percent}")
        suffix = "?" + "&".join(query) if query else ""
        answer = self._client._http.json("GET", f"{self._path}/{self.id}/breaks{suffix}")
        answer["data"] = {k: np.asarray(v) for k, v in (answer.get("data") or {}).items()}
        return answer

    def download(self, path=None):
        """Saves the HDF5 result file (to `path`, default job-<id>.h5); returns the path."""
        path = path or f"job-{self.id}.h5"
        self._client._http.download(f"{self._path}/{self.id}/result.h5", path)
        return path

    def result(self):
        """The HDF5 result file opened with h5py (read-only; a downloaded temporary copy
        that is deleted when the file is closed)."""
        import h5py
        fd, path = tempfile.mkstemp(suffix=".h5", prefix=f"porodem-job-{self.id}-")
        os.close(fd)
        try:
            self.download(path)
            handle = open(path, "rb")
        finally:
            os.unlink(path)  # the open handle keeps the data; nothing is left behind
        return h5py.File(handle, "r")


class Study(_Resource):
    _path = "/api/v1/studies"
    _events = "study"

    def _progress_text(self):
        c = self.data.get("counts") or {}
        done = sum(c.get(k, 0) for k in FINISHED)
        return f"{done}/{self.data.get('job_count', 0)} jobs, {c.get('running', 0)} running"

    def summary(self):
        """Per job, per group (mean and spread over seeds) and the f_t series (Fig. 10)."""
        return self._client._http.json("GET", f"{self._path}/{self.id}/summary")

    def jobs(self):
        """Every job of the study, however many (read a page at a time)."""
        return self._client.jobs(study=self.id, limit=None)


class Calibration(_Resource):
    _path = "/api/v1/calibrations"
    _events = "calibration"

    parameters = _field(
        "parameters", "The calibrated values of the free parameters (the latest guess while running).")

    @property
    def iterations(self):
        return self.data.get("iterations") or []

    result_parameters = _field(
        "result_parameters", "The whole calibrated parameter set: a study's base, ready to use.")

    stop_reason = _field("stop_reason")

    def _progress_text(self):
        p = self.data.get("progress") or {}
        return (f"iteration {p.get('iteration', 0)}/{self.data.get('max_iterations', '?')}, "
                f"{p.get('jobs_done', 0)}/{p.get('jobs_total', 0)} jobs")

    def _absorb(self, event, data):
        if event == "calibration" and data.get("id") == self.id:
            self.data = data
            return True
        return False

    def study(self, **overrides):
        """Starts a study from the calibrated set: `sweep` and `base` overrides as keywords."""
        base = dict(self.result_parameters or {})
        base.update(overrides.pop("base", {}))
        return self._client.submit_study(base=base, **overrides)
