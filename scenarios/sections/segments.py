"""[path]: the container's path in the vertical XZ plane: the paper's polyline of straight
segments (sec. 5.3), the same with its corners restored as tangent arcs (`corner_arcs`), or the
GA-IPSO path of [path_plan] moved to start at `start` (`source = "path_plan"`: the arm carries
the tank along the path the planner gives the ladle). A curved path is timed as a whole
(`timing.method = "min_time_path"`); the segments stay the paper's polyline."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class SegmentPath:
    start: tuple[float, ...] = spec(
        unit="m",
        length=(3, 3),
        doc="start of the container frame in the world (arm base) frame, x y z",
    )
    segment_lengths: tuple[float, ...] = spec(
        unit="m",
        lo=0.0,
        lo_open=True,
        hi=2.0,
        length=(1, 64),
        doc="length of each straight segment",
    )
    segment_angles: tuple[float, ...] = spec(
        unit="rad",
        lo=-3.1416,
        hi=3.1416,
        length=(1, 64),
        doc="direction of each segment in the XZ plane, from the +X "
        "horizontal toward +Z (the paper's theta_a)",
    )
    corner_arcs: float = spec(
        0.0,
        unit="mm",
        lo=0.0,
        hi=100.0,
        doc="total length of the tangent arcs joining the segments (one radius; the paper "
        "gave its 5 mm of arcs 'straight-line processing'); 0: sharp corners",
    )
    source: str = spec(
        "segments",
        choices=("segments", "path_plan"),
        doc="segments: the polyline (with corner_arcs); path_plan: the [path_plan] GA-IPSO path",
    )

    @property
    def curved(self) -> bool:
        """True when the path has no sharp corner: it is timed as a whole, not segment by
        segment."""
        return self.source == "path_plan" or self.corner_arcs > 0.0

    def check(self, where: Where) -> None:
        if self.source == "path_plan" and self.corner_arcs > 0.0:
            raise where.fail(
                "corner_arcs",
                self.corner_arcs * 1e3,
                "mm",
                "applies to the segment polyline only: must be 0 with source = 'path_plan'",
            )
        if len(self.segment_angles) != len(self.segment_lengths):
            raise where.fail(
                "segment_angles",
                list(self.segment_angles),
                "rad",
                f"must have one entry per segment ({len(self.segment_lengths)})",
            )
