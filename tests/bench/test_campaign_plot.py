"""The campaign's gates.png: each series told apart by colour, line style and marker, each axis
value named once in the legend, and the x axis with its unit (read from matplotlib's objects)."""

from __future__ import annotations

from pathlib import Path

import pytest

from bench.campaign.results import gates_figure, plot_gates
from bench.record.plot_common import plt

AXES = {
    "container.fill_depth": [0.06, 0.09, 0.12],
    "timing.method": ["min_time", "paper_piecewise"],
    "liquid.damping": ["boundary_layer", "empirical"],
}


def _rows() -> list[dict]:
    rows = []
    for depth in AXES["container.fill_depth"]:
        for method in AXES["timing.method"]:
            for damping in AXES["liquid.damping"]:
                value = 0.1 + depth + (0.01 if method == "min_time" else 0.0)
                rows.append(
                    {
                        "index": len(rows),
                        "values": {
                            "container.fill_depth": depth,
                            "timing.method": method,
                            "liquid.damping": damping,
                        },
                        "status": "pass",
                        "gates": {
                            "peak_slosh": {
                                "value": value,  # the damping law changes nothing: lines coincide
                                "unit": "rad",
                                "limit": 0.25,
                                "passed": True,
                                "margin": 0.25 - value,
                            }
                        },
                    }
                )
    return rows


@pytest.fixture
def fig():
    f = gates_figure(_rows(), AXES)
    yield f
    plt.close(f)


def test_the_x_axis_names_its_unit_and_the_y_axis_the_gates(fig) -> None:
    [ax] = fig.axes
    assert ax.get_xlabel() == "container.fill_depth [m]"
    assert ax.get_ylabel() == "peak_slosh [rad]"


def test_series_differ_in_colour_by_method_and_in_style_and_marker_by_damping(fig) -> None:
    [ax] = fig.axes
    lines = {line.get_label(): line for line in ax.get_lines() if line.get_label()[0] != "_"}
    assert set(lines) == {
        f"method = {m}, damping = {d}"
        for m in AXES["timing.method"]
        for d in AXES["liquid.damping"]
    }
    look = {k: (v.get_color(), v.get_linestyle(), v.get_marker()) for k, v in lines.items()}
    assert len(set(look.values())) == 4
    a = look["method = min_time, damping = boundary_layer"]
    b = look["method = min_time, damping = empirical"]
    assert a[0] == b[0] and a[1] != b[1] and a[2] != b[2]
    assert all(v.get_markerfacecolor() == "none" for v in lines.values())  # both show on overlap


def test_the_legend_names_each_value_once_in_a_column_per_axis(fig) -> None:
    [legend] = fig.legends
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == [
        "method = min_time",
        "method = paper_piecewise",
        "damping = boundary_layer",
        "damping = empirical",
    ]
    fig.canvas.draw()
    x = [t.get_window_extent().x0 for t in legend.get_texts()]
    assert x[0] == x[1] < x[2] == x[3]  # method in one column, damping in the next


def test_the_plot_is_written(tmp_path: Path) -> None:
    path = plot_gates(_rows(), AXES, tmp_path / "gates.png")
    assert path == tmp_path / "gates.png" and path.stat().st_size > 10_000
