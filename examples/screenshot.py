"""Write the loaded move operation's page and a screenshot of it in headless Chromium.

This made the picture in the README: python examples/screenshot.py docs/playback.png
"""

import argparse
import tempfile
from pathlib import Path

from chromium import screenshot  # beside this file

import excavator

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument(
    "png",
    nargs="?",
    default="playback.png",
    type=Path,
    help="the screenshot to write (default: playback.png)",
)
png = parser.parse_args().png
model = excavator.load_model()
op = excavator.move_operation(model)
with tempfile.TemporaryDirectory() as folder:
    page = Path(folder) / "move.html"
    excavator.viewer.write_page(
        model, op, page, title=f"loaded move operation, payload {model.payload_mass:.2f} kg"
    )
    screenshot(page, png, at_ms=1400, size=(1200, 675))
print(f"wrote {png}")
