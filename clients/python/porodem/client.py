"""The entry point: Client(url, token) -> jobs, studies, calibrations, events."""
import json

from .http import Http
from .resources import Calibration, Job, Study


class Client:
    """A running `porodem serve`. `token` is sent on POST and DELETE (when the service has one)."""

    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=30.0):
        self._http = Http(url, token, timeout)

    @property
    def url(self):
        return self._http.url

    def health(self):
        return self._http.json("GET", "/healthz")

    def parameters(self):
        """Every parameter field with unit, default and range, and the service's limits."""
        return self._http.json("GET", "/api/v1/parameters")

    def openapi(self):
        return self._http.json("GET", "/api/v1/openapi.json")

    # Jobs
    def submit(self, kind="tension", recompute=False, keep_final_state=False, **fields):
        """Submits one job: the fields of `porodem run --params` as keywords.
        keep_final_state: keep the end state, so that Job.continue_to() can take it further."""
        body = dict(fields)
        if kind != "tension":
            body["kind"] = kind
        if recompute:
            body["recompute"] = True
        if keep_final_state:
            body["keep_final_state"] = True
        return Job(self, self._http.json("POST", "/api/v1/jobs", body))

    def job(self, job_id):
        return Job(self, self._http.json("GET", f"/api/v1/jobs/{int(job_id)}"))

    def jobs(self, status=None, study=None, limit=100, offset=0):
        query = f"?limit={int(limit)}&offset={int(offset)}"
        if status:
            query += f"&status={status}"
        if study is not None:
            query += f"&study={int(study)}"
        return [Job(self, j) for j in self._http.json("GET", "/api/v1/jobs" + query)["jobs"]]

    # Studies
    def study(self, base=None, sweep=None, kind="tension", recompute=False):
        """Submits a study: `base` fields and `sweep` axes (field -> list of values)."""
        body = {"base": base or {}, "sweep": sweep or {}}
        if kind != "tension":
            body["kind"] = kind
        if recompute:
            body["recompute"] = True
        return Study(self, self._http.json("POST", "/api/v1/studies", body))

    def get_study(self, study_id):
        return Study(self, self._http.json("GET", f"/api/v1/studies/{int(study_id)}"))

    # Calibrations
    def calibrate(self, base=None, free=(), targets=None, seeds=(1,), tolerance=0.02,
                  max_iterations=None):
        """Starts a calibration: `free` parameter names, `targets` (figure -> value), the
        `seeds` to average over, the relative `tolerance`."""
        body = {"base": base or {}, "free": list(free), "targets": targets or {},
                "seeds": list(seeds), "tolerance": tolerance}
        if max_iterations is not None:
            body["max_iterations"] = max_iterations
        return Calibration(self, self._http.json("POST", "/api/v1/calibrations", body))

    def calibration(self, calibration_id):
        return Calibration(self, self._http.json("GET", f"/api/v1/calibrations/{int(calibration_id)}"))

    # Live events
    def events(self, job=None, study=None, calibration=None, timeout=None):
        """Yields (event_type, data) from /api/v1/events, optionally filtered. Runs until the
        stream closes or a read waits longer than `timeout` seconds (socket.timeout)."""
        query = [f"{k}={int(v)}" for k, v in (("job", job), ("study", study),
                                               ("calibration", calibration)) if v is not None]
        path = "/api/v1/events" + ("?" + "&".join(query) if query else "")
        for event, data, _ in self._http.events(path, timeout=timeout):
            try:
                yield event, json.loads(data)
            except ValueError:
                continue

    def __repr__(self):
        return f"Client({self.url!r})"
