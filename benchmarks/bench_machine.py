"""The machine a benchmark ran on, as the results record it (the `lscpu` model name)."""
from __future__ import annotations

import platform
import subprocess


def cpu_model() -> str:
    """`lscpu`'s "Model name" (e.g. "AMD EPYC"); the platform's processor string without it."""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_record(note: str = "") -> dict:
    """The machine block of a results JSON: CPU model, platform, versions, thread counts."""
    import os

    import numba
    return {"cpu": cpu_model(), "platform": platform.platform(),
            "python": platform.python_version(), "numba": numba.__version__,
            "cpu_count": os.cpu_count(), "numba_threads": numba.config.NUMBA_NUM_THREADS,
            "note": note}


def report(row: dict, keys, output, rows: list, note: str = "") -> None:
    """Print ``keys`` of the newest ``row`` as one JSON line, and (re)write ``output`` with
    the machine block and every row so far (``runs``), so an interrupted study keeps them."""
    import json
    print(json.dumps({k: row.get(k) for k in keys}), flush=True)
    with open(output, "w") as f:
        json.dump({"machine": machine_record(note), "units": "SI", "runs": rows}, f, indent=1)
