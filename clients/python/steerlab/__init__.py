"""steerlab — Python client of steerlabd (standard library only; numpy/pandas optional).

    import steerlab
    c = steerlab.Client("http://127.0.0.1:8080")
    r = c.run("pull", {"speed_kph": 100})
    print(r.metrics["pull_distance_m"])
"""
from .client import Client, Run, Stream, Sweep
from .errors import (Busy, Canceled, InvalidParam, LimitExceeded, MethodNotAllowed,
                     ModelFailed, NotFound, ParseError, SteerlabError, TransportError,
                     Unavailable)
from .results import FrameBatch, RunResult, SweepResult

__version__ = "0.1.0"
__all__ = ["Client", "Run", "Stream", "Sweep", "RunResult", "SweepResult", "FrameBatch",
           "SteerlabError", "ParseError", "NotFound", "MethodNotAllowed", "InvalidParam",
           "LimitExceeded", "Busy", "Canceled", "ModelFailed", "Unavailable", "TransportError"]
