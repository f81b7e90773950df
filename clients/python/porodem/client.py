"""The entry point: Client(url, token) -> jobs, studies, calibrations, events."""
import http.client
import json
import socket
import time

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

    def get(self, path):
        """Any GET of the API (`/api/v1/...`) as parsed JSON."""
        return self._http.json("GET", path)

    def post(self, path, body):
        """Any POST of the API with a JSON body; the parsed answer."""
        return self._http.json("POST", path, body)

    def get_text(self, path):
        """Any GET of the API as text (the report, /metrics)."""
        return self._http.text(path)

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

    def jobs(self, status=None, study=None, limit=100, offset=0, page_size=1000):
        """Jobs, newest first, from `offset`: at most `limit` (None: every one), read a page
        of `page_size` at a time (the service answers at most 1000 per request)."""
        found = []
        while limit is None or len(found) < limit:
            want = page_size if limit is None else min(page_size, limit - len(found))
            query = f"?limit={int(want)}&offset={int(offset + len(found))}"
            if status:
                query += f"&status={status}"
            if study is not None:
                query += f"&study={int(study)}"
            page = self._http.json("GET", "/api/v1/jobs" + query)
            found += [Job(self, j) for j in page["jobs"]]
            if not page["jobs"] or offset + len(found) >= page["total"]:
                break
        return found

    def purge(self, job_id):
        """Deletes the result files of a finished job (its record and summary stay);
        returns the job, now `purged`."""
        return Job(self, self._http.json("DELETE", f"/api/v1/jobs/{int(job_id)}?purge=true"))

    # Studies
    def submit_study(self, base=None, sweep=None, kind="tension", recompute=False):
        """Submits a study: `base` fields and `sweep` axes (field -> list of values)."""
        body = {"base": base or {}, "sweep": sweep or {}}
        if kind != "tension":
            body["kind"] = kind
        if recompute:
            body["recompute"] = True
        return Study(self, self._http.json("POST", "/api/v1/studies", body))

    def study(self, base=None, sweep=None, kind="tension", recompute=False):
        """The first name of submit_study(), kept for the scripts written with it: it submits,
        unlike job(), which fetches; new code says submit_study()."""
        return self.submit_study(base=base, sweep=sweep, kind=kind, recompute=recompute)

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
    def events(self, job=None, study=None, calibration=None, timeout=None, retry_for=30.0):
        """Yields (event_type, data) from /api/v1/events, optionally filtered. A dropped
        connection is opened again with Last-Event-ID, for up to `retry_for` seconds, and
        the stream goes on after the last event seen (the service first sends the current
        state again, with id 0). Runs until a read waits longer than `timeout` seconds
        (socket.timeout) or the service stays away longer than `retry_for`."""
        query = [f"{k}={int(v)}" for k, v in (("job", job), ("study", study),
                                               ("calibration", calibration)) if v is not None]
        path = "/api/v1/events" + ("?" + "&".join(query) if query else "")
        last_id, down_since = None, None
        while True:
            try:
                for event, data, event_id in self._http.events(path, timeout=timeout,
                                                               last_event_id=last_id):
                    down_since = None
                    seq = int(event_id) if event_id and event_id.isdigit() else 0
                    if seq and last_id is not None and seq <= last_id:
                        continue  # seen before the connection dropped
                    if seq:
                        last_id = seq
                    try:
                        payload = json.loads(data)
                    except ValueError:
                        continue
                    yield event, payload
            except socket.timeout:
                raise
            except (OSError, http.client.HTTPException):
                pass  # dropped: open again below
            down_since = down_since or time.monotonic()
            if time.monotonic() - down_since > retry_for:
                return
            time.sleep(0.2)

    def __repr__(self):
        return f"Client({self.url!r})"
