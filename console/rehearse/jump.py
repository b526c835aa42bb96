"""Jump to a cue with the runner's public commands: STOP, then GO and SKIP replayed.

The show is reset (STOP), every cue before the wanted one is started and skipped to its end, as
an operator with SKIP would, and the wanted cue's flight starts from where the previous cue
ended. Flights are planned exactly as in the show (each from the previous cue's arrival), so the
rehearsed flight is the one the audience will see. Simulation time does not advance through
skipped flights (SKIP is a cut).
"""

from __future__ import annotations

from domepilot.console.errors import ConsoleError
from domepilot.console.runner import State
from domepilot.devices.commands import CommandKind


def jump_to_cue(runner, index: int, *, source: str = "rehearse") -> None:
    """Leave ``runner`` flying cue ``index`` (0-based) from the end of cue ``index - 1``.

    The runner must not apply its own GO lockout (construct it with ``go_lockout_s=0``; the
    command stream applies the lockout to operator presses). Raises ConsoleError for a cue
    number outside the show.
    """
    n = len(runner.show.cues)
    if not 0 <= index < n:
        raise ConsoleError(f"cue {index + 1} is not in the show (it has cues 1 to {n})")
    runner.command(CommandKind.STOP, source=source, input_name="jump")
    # Each cue takes at most a GO and a SKIP; the bound only guards against a runner that
    # refuses a command here (a lockout, a state the table does not expect).
    for _ in range(4 * n + 4):
        state = runner.state
        if state is State.FLYING and runner.cue_index == index:
            return
        if state in (State.STANDBY, State.HOLDING):
            outcome = runner.command(CommandKind.GO, source=source, input_name="jump")
        elif state in (State.FLYING, State.PAUSED):
            outcome = runner.command(CommandKind.SKIP, source=source, input_name="jump")
        else:
            break
        if not outcome.accepted:
            raise ConsoleError(f"cannot jump to cue {index + 1}: {outcome.reason}")
    raise ConsoleError(f"cannot jump to cue {index + 1}: the runner ended in state "
                       f"{runner.state.value} at cue {runner.cue_index + 1}")
