"""The studies behind docs/: the paper's continuous-time reproduction, the sampled loop's stability, the inner loop.

``FIGURE_DIR``: where their ``main`` writes figures by default, under the working directory (the
checkout's ``docs/figures`` when run from its root); figures are written by :func:`fti.plots.save_figure`.
"""

from pathlib import Path

FIGURE_DIR = Path("docs") / "figures"


def new_figure(size: tuple[float, float]):
    """A matplotlib Figure with constrained layout on the Agg canvas (not registered with pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig
