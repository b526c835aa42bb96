"""Laptop rehearsal: a preview window onto the show, the keyboard as the button box.

    from domepilot.console.rehearse import RehearsalOptions, rehearse
    rehearse(show, scene, profile, RehearsalOptions(view="dome", size_px=512))

The window is the output layer's live window (console.output, the GL path of ``play --output
window:WxH``) showing the renderer's frames as a monitor view or as the dome fisheye, with the
status panel drawn beside them (:mod:`console.rehearse.window`). Keys are mapped to the devices
package's show commands (:mod:`console.rehearse.keys`) and pressed on a ``virtual://rehearse``
box that joins any real controllers in one :class:`devices.CommandStream`, so debounce and GO
lockout apply once; Esc stops on its second press within 2 s. pygame is imported only when the
window opens.
"""

from domepilot.console.rehearse.app import Rehearsal, RehearsalOptions, rehearse
from domepilot.console.rehearse.clock import ShowClock
from domepilot.console.rehearse.jump import jump_to_cue
from domepilot.console.rehearse.keys import (
                                   KEY_COMMANDS,
                                   RehearsalAction,
                                   RehearsalKey,
                                   command_for_key,
                                   interpret_key,
                                   rehearsal_mapping,
)
from domepilot.console.rehearse.navigate import orbit_pose
from domepilot.console.rehearse.script import ScriptStep, load_script

__all__ = ["Rehearsal", "RehearsalOptions", "rehearse", "ShowClock", "jump_to_cue", "KEY_COMMANDS", "RehearsalAction", "RehearsalKey",
           "command_for_key", "interpret_key", "rehearsal_mapping", "orbit_pose", "ScriptStep",
           "load_script"]
