"""The built-in scene at a fixed time (built once per session), and at the time the flights
from Curiosity to Phobos are about."""

import pytest

AT = "2026-12-14T20:00:00Z"


@pytest.fixture(scope="session")
def scene():
    from domepilot.engine.scene import Scene

    return Scene.default(at=AT)


#: Phobos below Curiosity's western horizon (87 deg round Mars from the rover, 17 deg below its
#: horizon), the case the Curiosity -> Phobos tests are about: the straight way passes through
#: Mars. At AT Phobos is 51 deg from the rover, in its sky (this was the configuration at AT
#: while Phobos's elements were read with the wrong epoch).
PHOBOS_BEHIND_MARS_AT = "2026-12-14T15:51:00Z"


@pytest.fixture(scope="session")
def phobos_behind_mars():
    from domepilot.engine.scene import Scene

    return Scene.default(at=PHOBOS_BEHIND_MARS_AT)
