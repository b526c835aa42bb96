"""Headless rendering: dome fisheye (domemaster), perspective and equirectangular frames.

```python
from domepilot.engine.render import Renderer, RenderSettings, FrameView, open_context, FrameWriter
settings = RenderSettings(size_px=1024, projection="fisheye", fov_deg=180.0, tilt_deg=0.0)
with Renderer(settings) as renderer:
    img = renderer.render(FrameView.from_scene(scene, pose))   # (H, W, 3) uint8, row 0 = top
```
See docs/rendering.md for the conventions. moderngl is imported only when a context is made.
"""

from domepilot.engine.errors import RenderSettingsError
from domepilot.engine.render.context import open_context
from domepilot.engine.render.deepsky import GalaxyView
from domepilot.engine.render.output import FrameWriter, parse_frame_range, render_sequence
from domepilot.engine.render.renderer import Renderer
from domepilot.engine.render.settings import RenderSettings, output_settings
from domepilot.engine.render.view import BodyView, FrameView, MarkerView, PathDebug, SpriteView, TrailView

__all__ = ["Renderer", "RenderSettings", "RenderSettingsError", "FrameView", "BodyView", "GalaxyView",
           "MarkerView", "SpriteView", "TrailView", "PathDebug", "open_context", "FrameWriter",
           "parse_frame_range", "render_sequence", "output_settings"]
