#!/usr/bin/env python3
"""Runs a list of jobs through a running `porodem serve` and keeps each summary.

    bench/serve_jobs.py URL OUT_DIR < CASES

CASES: one job per line, `NAME JSON` (the job's fields); and optionally lines
`@study JSON`, a study's body (base, sweep) for POST /api/v1/studies. Without study lines
every job whose OUT_DIR/NAME.json does not exist yet is submitted on its own (POST
/api/v1/jobs). With them, the studies are submitted instead ("recompute": true in both
ways, so that a result of an earlier run is never shared): the service queues each study's
jobs longest first, as it does for any user's study; each job of the studies is named by the
one case whose fields its parameters all equal, and every case must be some job of them.
Follows the jobs (GET /api/v1/jobs/{id} every 2 s, progress on stderr) and writes each
succeeded job's summary to OUT_DIR/NAME.json, a failed job's error to OUT_DIR/NAME.failed.
Prints the wall time from the first submission to the last job finished, the figure issue
20 sets a target for. Exits 1 when a job failed. Standard library only.
"""
import json
import pathlib
import sys
import time
import urllib.request


def call(url, method="GET", body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read())


def matches(fields, params):
    return all(k in params and params[k] == v for k, v in fields.items())


def submit_studies(base, studies, cases):
    """Submits every study; returns {job id: case name}."""
    pending = {}
    for body in studies:
        study = call(f"{base}/api/v1/studies", "POST", dict(body, recompute=True))
        for job_id in study["job_ids"]:
            params = call(f"{base}/api/v1/jobs/{job_id}")["params"]
            names = [name for name, fields in cases if matches(fields, params)]
            if len(names) != 1:
                sys.exit(f"job {job_id} of study {study['id']} matches {len(names)} cases: {names}")
            pending[job_id] = names[0]
    missing = {name for name, _ in cases} - set(pending.values())
    if missing or len(set(pending.values())) != len(pending):
        sys.exit(f"the studies do not hold every case once; missing: {sorted(missing)}")
    return pending


def main():
    base, out = sys.argv[1].rstrip("/"), pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    cases, studies = [], []
    for line in sys.stdin:
        if not line.strip():
            continue
        name, fields = line.split(" ", 1)
        if name == "@study":
            studies.append(json.loads(fields))
        else:
            cases.append((name, json.loads(fields)))
    t0 = time.monotonic()
    if studies:
        pending = submit_studies(base, studies, cases)
    else:
        pending = {}
        for name, fields in cases:
            if (out / f"{name}.json").exists():
                continue
            job = call(f"{base}/api/v1/jobs", "POST", dict(fields, recompute=True))
            pending[job["id"]] = name
    total, failed, last = len(pending), 0, time.monotonic()
    while pending:
        time.sleep(2)
        for job_id, name in list(pending.items()):
            job = call(f"{base}/api/v1/jobs/{job_id}")
            if job["status"] == "succeeded":
                (out / f"{name}.json").write_text(json.dumps(job["summary"]))
            elif job["status"] in ("failed", "cancelled"):
                (out / f"{name}.failed").write_text(json.dumps(job, indent=1))
                failed += 1
            else:
                continue
            del pending[job_id]
            last = time.monotonic()
            print(f"done {name} ({total - len(pending)} of {total}, {last - t0:.0f} s)", file=sys.stderr)
    print(json.dumps({"jobs": total, "failed": failed, "wall_s": round(last - t0, 1),
                      "submitted_as": "studies" if studies else "jobs"}))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
