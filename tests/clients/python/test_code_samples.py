"""The curl and Python examples of the OpenAPI document (x-codeSamples, shown on /api/docs)
run against a real service, so that they cannot rot: every read, and the submissions of a
job and a study. Job 1 and study 1 are made first (the examples name them); the examples
that need a calibration or a reproduction, or that cancel, are only checked for being there."""
import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT, TINY, Server

SAMPLE_SERVER = "http://127.0.0.1:8080"
# Not run: they need a calibration or a reproduction (minutes), or cancel and purge job 1.
NOT_RUN = {"getCalibration", "cancelCalibration", "submitCalibration", "getReproduction",
           "getReproductionReport", "submitReproduction", "cancelJob", "cancelStudy", "continueJob"}


@pytest.fixture(scope="module")
def service():
    s = Server()
    import porodem
    client = porodem.Client(s.url)
    job = client.submit(**TINY, seed=1).wait(progress=False, timeout=120)
    study = client.study(base=TINY, sweep={"seed": [1, 2]}).wait(progress=False, timeout=180)
    assert (job.id, study.id) == (1, 1) and job.status == study.status == "succeeded"
    yield s, client.openapi()
    s.stop()


def operations(doc):
    for path, item in doc["paths"].items():
        for method, op in item.items():
            yield path, method, op


def test_every_operation_has_a_curl_and_a_python_example(service):
    _, doc = service
    for path, method, op in operations(doc):
        labels = [s["label"] for s in op.get("x-codeSamples", [])]
        assert "curl" in labels and "Python client" in labels, f"{method} {path}: {labels}"
        for s in op["x-codeSamples"]:
            assert SAMPLE_SERVER in s["source"], f"{op['operationId']}: {s['source']}"


def runnable(doc):
    return [(op["operationId"], s) for _, method, op in operations(doc)
            if op["operationId"] not in NOT_RUN and (method == "get" or op["operationId"].startswith("submit"))
            for s in op["x-codeSamples"]]


def test_the_safe_examples_run(service, tmp_path):
    server, doc = service
    ran = []
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "clients", "python"))
    for op_id, sample in runnable(doc):
        source = sample["source"].replace(SAMPLE_SERVER, server.url)
        if sample["lang"] == "Shell":
            events = op_id == "followEvents"
            # --fail: an error status fails the example; the event stream never ends by itself.
            source = re.sub(r"^curl ", "curl --fail --max-time 3 " if events else "curl --fail ", source)
            r = subprocess.run(["bash", "-c", source], cwd=tmp_path, capture_output=True, text=True, timeout=60)
            ok = (r.returncode == 28 and "event: status" in r.stdout) if events else r.returncode == 0
        else:
            r = subprocess.run([sys.executable, "-c", source], cwd=tmp_path, env=env, capture_output=True,
                               text=True, timeout=120)
            ok = r.returncode == 0 and r.stdout.strip()
        assert ok, f"{op_id} ({sample['label']}) exit {r.returncode}:\n{source}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
        ran.append(op_id)
    assert {"submitJob", "submitStudy", "getJobCurve", "followEvents", "getParameters"} <= set(ran)
    assert (tmp_path / "job-1.h5").stat().st_size > 0
