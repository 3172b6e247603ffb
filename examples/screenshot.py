"""Write the loaded move operation's page and a screenshot of it in headless Chromium.

This made the picture in the README: python examples/screenshot.py docs/playback.png
"""

import sys
import tempfile
from pathlib import Path

import excavator

png = Path(sys.argv[1] if len(sys.argv) > 1 else "playback.png")
model = excavator.load_model()
op = excavator.move_operation(model)
with tempfile.TemporaryDirectory() as folder:
    page = Path(folder) / "move.html"
    excavator.viewer.write_page(
        model, op, page, title=f"loaded move operation, payload {model.payload_mass:.2f} kg")
    excavator.viewer.screenshot(page, png, at_ms=1400, size=(1200, 675))
print(f"wrote {png}")
