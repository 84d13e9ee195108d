"""The CAN backend's part of a run's summary (`drivers.registry.Backend.report`): the bus log's
name, its dry-run report (its layout says whether the run was paced) and the fault block."""

from __future__ import annotations

from drivers.base import Diagnostics


def run_report(diag: Diagnostics) -> dict:
    if diag.bus_log is None:
        return {}
    from drivers.can.master.faults import fault_report
    from drivers.can.tools.dry_run import dry_run_report

    return {
        "bus_log": diag.bus_log.name,
        "dry_run": dry_run_report(diag.bus_log),
        "fault": fault_report(diag),
        # what the drives' file lacked: the master's skips and their consequences
        "drive_file_notes": list(diag.notes),
    }
