"""What the machine has: memory available now and in total, for refusing a run that cannot fit."""
from __future__ import annotations

import os


def memory_bytes() -> tuple[int | None, int | None]:
    """(available, total) physical memory in bytes; None where the platform does not say.

    ``available`` is what a new process can take without swapping: psutil's
    figure when psutil is installed, else Linux's ``MemAvailable``, else the
    free pages from ``sysconf``.
    """
    try:
        import psutil
        vm = psutil.virtual_memory()
        return int(vm.available), int(vm.total)
    except ImportError:
        pass
    available = total = None
    try:
        page = os.sysconf("SC_PAGE_SIZE")
        total = page * os.sysconf("SC_PHYS_PAGES")
        available = page * os.sysconf("SC_AVPHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        pass
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    available = int(line.split()[1]) * 1024
                    break
    except OSError:
        pass
    return available, total


def gib(n: float) -> str:
    """A byte count in GiB for a message (EiB-sized estimates stay readable as 6.9e+09 GiB)."""
    g = n / 2**30
    return f"{g:.3g} GiB"
