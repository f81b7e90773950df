"""The Python client against the real service: jobs, curves as numpy arrays, HDF5, studies,
calibrations, events, refusals, the token."""
import io
import h5py
import numpy as np
import pytest

import porodem
from conftest import TINY


def test_submit_wait_and_curve(client):
    job = client.submit(**TINY, seed=11)
    assert isinstance(job, porodem.Job)
    assert job.status in ("queued", "running")
    bar = io.StringIO()
    assert job.wait(progress=bar, timeout=120) is job
    assert job.status == "succeeded"
    assert f"job {job.id} [" in bar.getvalue() and "100.0 %" in bar.getvalue()
    curve = job.curve()
    assert isinstance(curve["strain"], np.ndarray) and isinstance(curve["stress"], np.ndarray)
    assert curve["strain"].shape == curve["stress"].shape and len(curve["strain"]) > 10
    assert curve.units["stress"] == "Pa"
    # The curve's peak is the summary's tensile strength.
    assert curve["stress"].max() == pytest.approx(job.summary["tensile_strength_mpa"] * 1e6, rel=1e-6)


def test_hdf5_download_and_result(client, tmp_path):
    job = client.submit(**TINY, seed=12).wait(progress=False, timeout=120)
    path = job.download(str(tmp_path / "r.h5"))
    with h5py.File(path, "r") as f:
        assert "curve" in f and "specimen" in f
    with job.result() as f:
        assert f.attrs["complete"] in (1, True)
        assert len(f["curve"]["stress"]) == len(job.curve()["stress"])


def test_study_waits_and_summarises(client):
    study = client.submit_study(base=TINY, sweep={"seed": [21, 22], "saturation": [0.0]})
    assert isinstance(study, porodem.Study)
    study.wait(progress=False, timeout=180)
    assert study.status == "succeeded"
    summary = study.summary()
    assert summary["groups"][0]["tensile_strength_mpa"]["n"] == 2
    assert sorted(j.params["seed"] for j in study.jobs()) == [21, 22]


def test_events_follow_a_job(client):
    job = client.submit(**TINY, seed=13)
    seen = []
    for event, data in client.events(job=job.id, timeout=60):
        seen.append((event, data["id"], data["status"]))
        if data["status"] in porodem.resources.FINISHED:
            break
    assert seen[-1] == ("status", job.id, "succeeded")
    assert all(job_id == job.id for _, job_id, _ in seen)


def test_calibration_to_a_measured_modulus(client):
    # The target is what E_c = 35 GPa gives on this specimen; start from 27 GPa.
    reference = client.submit(**TINY, seed=31, contact_modulus_gpa=35.0).wait(progress=False, timeout=120)
    target = reference.summary["elastic_modulus_gpa"]
    cal = client.calibrate(base=TINY, free=["contact_modulus_gpa"],
                           targets={"elastic_modulus_gpa": target}, seeds=[31], tolerance=0.02)
    assert isinstance(cal, porodem.Calibration)
    cal.wait(progress=False, timeout=300)
    assert cal.status == "succeeded", cal.data.get("message")
    assert cal.stop_reason == "converged"
    best = cal.iterations[cal.data["best_iteration"]]
    assert abs(best["targets"]["elastic_modulus_gpa"]["mean"] / target - 1) <= 0.02
    assert cal.result_parameters["contact_modulus_gpa"] == cal.parameters["contact_modulus_gpa"]
    study = cal.study(sweep={"seed": [31]})
    assert study.data["base"]["contact_modulus_gpa"] == cal.parameters["contact_modulus_gpa"]


def test_refusals_name_the_field(client):
    with pytest.raises(porodem.ApiError) as e:
        client.submit(saturation=2.0)
    assert e.value.status == 400 and e.value.code == "out_of_range" and e.value.field == "saturation"
    with pytest.raises(porodem.ApiError) as e:
        client.calibrate(free=["damping"], targets={"elastic_modulus_gpa": 16})
    assert e.value.field == "free[0]"
    with pytest.raises(porodem.ApiError) as e:
        client.job(999999)
    assert e.value.status == 404


def test_token_is_sent_on_writes(token_server):
    with pytest.raises(porodem.ApiError) as e:
        porodem.Client(token_server.url).submit(**TINY)
    assert e.value.status == 401
    job = porodem.Client(token_server.url, token="s3cret").submit(**TINY, seed=41)
    assert job.id > 0
    assert porodem.Client(token_server.url).job(job.id).id == job.id  # reads need none
    porodem.Client(token_server.url, token="s3cret").job(job.id).cancel()


def test_wait_times_out(client):
    job = client.submit(**dict(TINY, strain_rate_per_s=0.01), seed=51)
    with pytest.raises(porodem.WaitTimeout):
        job.wait(progress=False, timeout=0.5)
    job.cancel()
    assert job.status == "cancelled"


def test_a_finished_job_continues_to_a_larger_strain(client):
    short = dict(TINY, max_strain_percent=0.012, stop_stress_fraction=0, seed=13)
    first = client.submit(keep_final_state=True, **short).wait(progress=False, timeout=120)
    assert first.status == "succeeded" and first.data["keep_final_state"] is True
    further = first.continue_to(max_strain_percent=0.03).wait(progress=False, timeout=120)
    assert further.status == "succeeded" and further.data["continues_job"] == first.id
    assert further.resumed_from_step is None  # a continuation, not a resume
    longer = client.submit(recompute=True, **dict(short, max_strain_percent=0.03)).wait(progress=False, timeout=120)
    assert np.array_equal(further.curve()["stress"], longer.curve()["stress"])
    with pytest.raises(porodem.ApiError) as refused:
        first.continue_to(max_strain_percent=0.005)
    assert refused.value.field == "max_strain_percent"


def test_compression_job_and_a_study_over_the_test(client):
    # Issue 22: the same client, test="compression": f_c positive in compression, the lateral
    # gauge on the curve; a study sweeps the test and reports both strengths.
    job = client.submit(**TINY, seed=31, test="compression", max_strain_percent=0.02).wait(progress=False, timeout=180)
    assert job.status == "succeeded"
    s = job.summary
    assert s["test"] == "compression" and "tensile_strength_mpa" not in s
    curve = job.curve()
    assert curve["stress"].max() == pytest.approx(s["compressive_strength_mpa"] * 1e6, rel=1e-6)
    assert curve["lateral_strain"][-1] > 0  # the sides move out
    study = client.study(base={**TINY, "max_strain_percent": 0.02}, sweep={"seed": [32], "test": ["tension", "compression"]})
    study.wait(progress=False, timeout=240)
    groups = study.summary()["groups"]
    assert {g["test"] for g in groups} == {"tension", "compression"}
    by_test = {g["test"]: g for g in groups}
    assert by_test["compression"]["compressive_strength_mpa"]["n"] == 1
    assert by_test["tension"]["tensile_strength_mpa"]["n"] == 1
