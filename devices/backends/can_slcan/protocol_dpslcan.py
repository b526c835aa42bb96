"""pyserial's URL handler for ``dpslcan://TOKEN/PORT`` (see the package): ``Serial`` is the class
``serial.serial_for_url`` builds."""

from domepilot.devices.backends.can_slcan import CheckedLines as Serial

__all__ = ["Serial"]
