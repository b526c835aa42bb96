"""The operator's view of a live show in the terminal (``domepilot play``).

```python
from domepilot.console.operator import start_operator_view
view = start_operator_view(show, runner, stream, events, plans=plans, profile=profile, fps=fps)
play_loop(runner, stream, clock, fps=fps, virtual=False, events=events, on_frame=view.frame)
view.close()
```
``OperatorState.snapshot()`` gives the same content as data (tests render it with
``render_text``). See docs/shows.md ("The operator's view").
"""

from domepilot.console.operator.escape import EscapeGuard
from domepilot.console.operator.panel import plain_line, render_panel, render_text
from domepilot.console.operator.snapshot import (
    ControllerLine,
    CueLine,
    FrameMeter,
    OperatorSnapshot,
    OperatorState,
    OutputLine,
    comfort_warnings,
)
from domepilot.console.operator.view import OperatorView, keys_legend, start_operator_view

__all__ = ["EscapeGuard", "OperatorState", "OperatorSnapshot", "CueLine", "ControllerLine", "OutputLine", "FrameMeter",
           "OperatorView", "start_operator_view", "keys_legend", "comfort_warnings", "render_panel",
           "render_text", "plain_line"]
