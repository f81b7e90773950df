"""The documented install command works offline on Debian 12: a venv over the system's
numpy and h5py, the checkout installed editable without any package registry."""
import os
import subprocess
import sys

from conftest import ROOT


def test_documented_install_command(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    pip = venv / "bin" / "pip"
    # The command from clients/python/README.md and README.md, verbatim but for the paths.
    result = subprocess.run([str(pip), "install", "--no-index", "--no-build-isolation", "-e",
                             os.path.join(ROOT, "clients", "python")],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    shown = subprocess.run([str(venv / "bin" / "python"), "-c",
                            "import porodem, numpy, h5py; print(porodem.__file__)"],
                           capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout.strip().startswith(os.path.join(ROOT, "clients", "python", "porodem"))
