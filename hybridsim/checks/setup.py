"""Hybrid computer setup from a run tape (seed Fig. 5.4-1): pots set and listed,
static check, ICs set, dynamic check.  ``hybridsim run`` calls
:func:`setup_machine` before the production run."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..progress import stage
from ..report.files import write_json
from .dynamic_check import DynamicReport, dynamic_check, dynamic_table, switching_table
from .static_check import StaticReport, static_check, static_table
from ..report.terminal import styled


@dataclass
class SetupReport:
    pots: list[dict] = field(default_factory=list)
    static: StaticReport | None = None
    dynamic: DynamicReport | None = None
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return (self.static is None or self.static.passed) and (self.dynamic is None or self.dynamic.passed)

    def as_dict(self) -> dict:
        return {"passed": self.passed, "pots": self.pots,
                "static_check": self.static.as_dict() if self.static else None,
                "dynamic_check": self.dynamic.as_dict() if self.dynamic else None}


def setup_machine(tape, console, report_to=None, *, static: bool = True, dynamic: bool = True,
                  out_dir: str | Path | None = None) -> SetupReport:
    """Set up and check the machine as in seed Fig. 5.4-1.

    ``report_to``: a rich Console for the checks' tables (None: silent; the pot listing
    is printed by the caller, :func:`hybridsim.api.run`/:func:`~hybridsim.api.check`, as the
    report layer renders it).  ``out_dir``: where the JSON report and the dynamic-check strip
    chart go (None: no files).  The console is left in mode IC at the tape's ICs, ready for
    the run.
    """
    from ..digital.pacing import pace_settings
    from ..tape.pot_listing import pot_listing
    pace_settings(tape)     # the tape's pace: (read when it runs) is refused now if it is garbage
    stage("setting the pots")
    rep = SetupReport(pots=pot_listing(tape, console))
    if static and tape.sections.get("static_check"):
        stage("static check")
        rep.static = static_check(tape, console)
        if report_to is not None:
            report_to.print(static_table(rep.static))
            report_to.print(styled(("static check passed", "green") if rep.static.passed else
                                   ("static check FAILED:", "bold red"),
                                   "" if rep.static.passed else " " + ", ".join(rep.static.failed_ids),
                                   f"; overloads: {', '.join(rep.static.overloads)}"
                                   if rep.static.overloads else ""))
    for iid, ic in tape.ics.items():
        console.set_ic(iid, ic)
    console.reset()
    if dynamic and tape.sections.get("dynamic_check"):
        plot = Path(out_dir) / "dynamic_check.png" if out_dir else None
        rep.dynamic = dynamic_check(tape, kernel=console.kernel, plot=plot)
        if plot:
            rep.files["dynamic_plot"] = rep.dynamic.plot
        if report_to is not None:
            report_to.print(dynamic_table(rep.dynamic))
            if rep.dynamic.switchings:
                report_to.print(switching_table(rep.dynamic))
            report_to.print(styled(("dynamic check passed", "green")) if rep.dynamic.passed else
                            styled(("dynamic check FAILED:", "bold red"),
                                   " " + ", ".join(rep.dynamic.failed or [rep.dynamic.status])))
    if out_dir:
        stage("writing the setup report")
        rep.files["setup_json"] = write_json(Path(out_dir) / "setup.json", rep.as_dict())
    return rep
