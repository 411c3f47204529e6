"""The machine line every benchmark prints."""

import datetime
import os
import platform


def machine() -> str:
    import numpy
    import scipy

    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{datetime.date.today().isoformat()} | {cpu} | {os.cpu_count()} cores | Python "
            f"{platform.python_version()} | numpy {numpy.__version__} | scipy {scipy.__version__}")
