"""purge(), paging past one page, and an event stream resumed with Last-Event-ID."""
import pytest

import porodem
from porodem.errors import ApiError

from conftest import TINY


def test_purge_keeps_the_job_and_its_summary(client):
    job = client.submit(**TINY, seed=31).wait(progress=False, timeout=120)
    assert job.status == "succeeded" and not job.purged
    ft = job.summary["tensile_strength_mpa"]
    assert job.purge() is job
    assert job.purged and client.job(job.id).purged
    assert client.job(job.id).summary["tensile_strength_mpa"] == ft
    with pytest.raises(ApiError) as refused:
        job.curve()
    assert refused.value.status == 410


def test_lists_are_read_a_page_at_a_time(client):
    study = client.study(base=TINY, sweep={"seed": [41, 42, 43, 44, 45]})
    # Three pages of two (the last one short): every job once.
    paged = client.jobs(study=study.id, limit=None, page_size=2)
    assert sorted(j.params["seed"] for j in paged) == [41, 42, 43, 44, 45]
    assert len({j.id for j in paged}) == 5
    assert [j.id for j in client.jobs(study=study.id, limit=3, page_size=2)] == [j.id for j in paged[:3]]
    assert len(study.jobs()) == 5
    study.wait(progress=False, timeout=180)


def test_events_resume_after_a_dropped_connection_with_last_event_id(client, monkeypatch):
    # Slower than TINY (a few seconds), so that it reports progress while followed.
    job = client.submit(**dict(TINY, strain_rate_per_s=0.05), seed=51)
    real = client._http.events
    calls = []

    def dropping(path, timeout=None, last_event_id=None):
        calls.append(last_event_id)
        stream = real(path, timeout=timeout, last_event_id=last_event_id)
        if len(calls) > 1:
            yield from stream
            return
        # The first connection breaks right after its first numbered event.
        for item in stream:
            yield item
            if item[2] and item[2] != "0":
                stream.close()
                raise ConnectionResetError("dropped by the test")

    monkeypatch.setattr(client._http, "events", dropping)
    seen = []
    for event, data in client.events(job=job.id, timeout=60):
        seen.append(data["status"])
        if data["status"] in porodem.resources.FINISHED:
            break
    assert len(calls) >= 2, "the stream was not opened again"
    assert calls[0] is None
    assert calls[1] is not None and int(calls[1]) > 0, "the second connection sent no Last-Event-ID"
    assert seen[-1] == "succeeded"
