"""HTTP with the standard library only: JSON requests, file downloads, Server-Sent Events."""
import json
import urllib.error
import urllib.parse
import urllib.request

from .errors import ApiError


class Http:
    def __init__(self, url, token=None, timeout=30.0):
        parsed = urllib.parse.urlparse(url)
        if parsed.scheme not in ("http", "https") or not parsed.netloc:
            raise ValueError(f"url must look like http://host:port, got {url!r}")
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout

    def _request(self, method, path, body=None, accept="application/json"):
        headers = {"Accept": accept}
        data = None
        if body is not None:
            data = json.dumps(body).encode()
            headers["Content-Type"] = "application/json"
        if self.token and method in ("POST", "PUT", "PATCH", "DELETE"):
            headers["Authorization"] = f"Bearer {self.token}"
        return urllib.request.Request(self.url + path, data=data, headers=headers, method=method)

    def _open(self, request, timeout):
        try:
            return urllib.request.urlopen(request, timeout=timeout)
        except urllib.error.HTTPError as e:
            raise _api_error(e) from None

    def json(self, method, path, body=None):
        with self._open(self._request(method, path, body), self.timeout) as r:
            return json.loads(r.read().decode() or "null")

    def text(self, path):
        with self._open(self._request("GET", path, accept="*/*"), self.timeout) as r:
            return r.read().decode("utf-8", "replace")

    def download(self, path, out_path, chunk=1 << 20):
        """Streams `path` into `out_path`; returns the bytes written."""
        written = 0
        with self._open(self._request("GET", path, accept="*/*"), self.timeout) as r, \
                open(out_path, "wb") as out:
            while True:
                block = r.read(chunk)
                if not block:
                    return written
                out.write(block)
                written += len(block)

    def events(self, path, timeout=None, last_event_id=None):
        """Yields (event, data, id) from a Server-Sent Events stream until it closes.
        `timeout` bounds the wait for each line (the service sends a keep-alive every 15 s);
        `last_event_id` is sent as Last-Event-ID (a stream resumed after a broken one)."""
        request = self._request("GET", path, accept="text/event-stream")
        if last_event_id is not None:
            request.add_header("Last-Event-ID", str(last_event_id))
        with self._open(request, timeout if timeout is not None else 60.0) as r:
            event, data, last_id = "message", [], None
            for raw in r:
                line = raw.decode("utf-8", "replace").rstrip("\r\n")
                if not line:
                    if data:
                        yield event, "\n".join(data), last_id
                    event, data = "message", []
                elif line.startswith(":"):
                    continue
                else:
                    name, _, value = line.partition(":")
                    value = value[1:] if value.startswith(" ") else value
                    if name == "event":
                        event = value
                    elif name == "data":
                        data.append(value)
                    elif name == "id":
                        last_id = value

def _api_error(e):
    try:
        body = json.loads(e.read().decode())
        err = body["error"]
        return ApiError(e.code, err.get("code", "error"), err.get("message", ""), err.get("field"))
    except (ValueError, KeyError, TypeError):
        return ApiError(e.code, "http_error", str(e.reason))
