"""Python client of the PoroDEM service: submit jobs, studies and calibrations, wait with a
progress bar, read curves as numpy arrays, download HDF5 results, follow live events.

    import porodem
    client = porodem.Client("http://127.0.0.1:8080")
    job = client.submit(width_mm=8, height_mm=8, strain_rate_per_s=1.0).wait()
    curve = job.curve()          # curve["strain"], curve["stress"]: numpy arrays (SI)
"""
from .client import Client
from .errors import ApiError, WaitTimeout
from .resources import Calibration, Curve, Job, Study

__all__ = ["Client", "ApiError", "WaitTimeout", "Job", "Study", "Calibration", "Curve"]
__version__ = "0.1.0"
