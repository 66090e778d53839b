"""Typed errors: every error steerlabd answers is ``{"error":{"code","message","param"}}``.

Each ``code`` maps to one exception class (all subclasses of :class:`SteerlabError`), so a
caller can ``except steerlab.InvalidParam as e: print(e.param, e.message)``. The HTTP status
is kept too; a code this client does not know still raises :class:`SteerlabError`.
"""


class SteerlabError(Exception):
    """An error answered by steerlabd (or a transport failure, code ``io_error``)."""

    def __init__(self, code, message, param=None, status=None):
        super().__init__(message)
        self.code = code
        self.message = message
        self.param = param or None
        self.status = status

    def __str__(self):
        where = " (param %s)" % self.param if self.param else ""
        return "%s: %s%s" % (self.code, self.message, where)


class ParseError(SteerlabError):
    """400: malformed JSON, unknown or duplicate keys, wrong types, unknown channel."""


class NotFound(SteerlabError):
    """404: unknown route, model, run or sweep (or a stored series' channel)."""


class MethodNotAllowed(SteerlabError):
    """405."""


class InvalidParam(SteerlabError):
    """422: a value out of range or an inconsistent combination; ``param`` names it."""


class LimitExceeded(SteerlabError):
    """413/422: body, frame, step, wall-time or case limits."""


class Busy(SteerlabError):
    """429: queue or streams full; ``retry_after`` seconds when the server said."""

    retry_after = None


class Canceled(SteerlabError):
    """The run was canceled (499, or a canceled run's state)."""


class ModelFailed(SteerlabError):
    """500: the model itself failed (integrator, limits inside the run)."""


class Unavailable(SteerlabError):
    """503: the daemon is stopping, or out of memory; 501: not built in."""


class TransportError(SteerlabError):
    """The daemon could not be reached, or answered something that is not the API's JSON."""


_BY_CODE = {
    "parse_error": ParseError,
    "not_found": NotFound,
    "method_not_allowed": MethodNotAllowed,
    "invalid_param": InvalidParam,
    "limit_exceeded": LimitExceeded,
    "busy": Busy,
    "canceled": Canceled,
    "model_failed": ModelFailed,
    "io_error": ModelFailed,
    "unavailable": Unavailable,
    "out_of_memory": Unavailable,
    "not_implemented": Unavailable,
}


def from_document(doc, status=None):
    """The exception for an error document ``{"error":{...}}`` (or its inner object)."""
    err = doc.get("error", doc) if isinstance(doc, dict) else {}
    if not isinstance(err, dict):
        err = {}
    code = err.get("code") or "error"
    cls = _BY_CODE.get(code, SteerlabError)
    return cls(code, err.get("message") or "error %s" % status, err.get("param"), status)
