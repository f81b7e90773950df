"""A real `porodem serve` for the client tests: started once per session on a free port
with its own data folder (the binary from PORODEM_BINARY, set by CTest)."""
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.request

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))

# Tiny dynamic specimens: each run takes well under a second.
TINY = {"width_mm": 8, "height_mm": 8, "strain_rate_per_s": 1.0}


class Server:
    def __init__(self, token=None):
        binary = os.environ.get("PORODEM_BINARY") or os.path.join(ROOT, "build", "porodem")
        out = os.environ.get("PORODEM_TEST_OUTPUT") or tempfile.gettempdir()
        self.data = tempfile.mkdtemp(prefix="python-client-", dir=out)
        args = [binary, "serve", "--port", "0", "--data", self.data, "--workers", "2"]
        if token:
            args += ["--token", token]
        self.process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        line = self.process.stdout.readline()
        match = re.search(r"listening on (http://[^/ ]+)/", line)
        if not match:
            self.process.kill()
            raise RuntimeError(f"porodem serve did not start: {line!r}")
        self.url = match.group(1)
        deadline = time.monotonic() + 20
        while True:
            try:
                urllib.request.urlopen(self.url + "/healthz", timeout=2).read()
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.1)

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()


@pytest.fixture(scope="session")
def server():
    s = Server()
    yield s
    s.stop()


@pytest.fixture(scope="session")
def token_server():
    s = Server(token="s3cret")
    yield s
    s.stop()


@pytest.fixture()
def client(server):
    import porodem
    return porodem.Client(server.url)
