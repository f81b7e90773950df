"""The service's refusals as one exception type."""


class ApiError(Exception):
    """A 4xx or 5xx answer: `status`, and the service's `code`, `message` and `field`."""

    def __init__(self, status, code, message, field=None):
        self.status = status
        self.code = code
        self.message = message
        self.field = field
        where = f" (field {field})" if field else ""
        super().__init__(f"{status} {code}: {message}{where}")


class WaitTimeout(TimeoutError):
    """wait(timeout=...) ran out before the job, study or calibration finished."""
