"""The example script (docs/examples/saturation_fig10.py) runs against the service and
writes the figure; here on the small saturation study, on tiny specimens."""
import json
import os
import subprocess
import sys

from conftest import ROOT, TINY


def test_fig10_example_writes_the_figure(server, tmp_path):
    study = tmp_path / "study.json"
    study.write_text(json.dumps({"base": dict(TINY, notch_depth_mm=1.0),
                                 "sweep": {"saturation": [0.0, 1.0], "seed": [1, 2]}}))
    out = tmp_path / "fig10.png"
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "clients", "python"))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "docs", "examples", "saturation_fig10.py"),
                        "--server", server.url, "--study", str(study), "--out", str(out)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "S = 1.00" in r.stdout and "f_t =" in r.stdout
