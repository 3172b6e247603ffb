"""The live viewer's server: meshcat's bridge, bound to loopback only, as a child process.

meshcat's own server listens for browsers on every interface (0.0.0.0 and ::), and it
outlives its parent when that parent is killed. This one binds its web server and its zmq
socket to 127.0.0.1 only (SECURITY.md), and it exits as soon as its standard input closes:
when the ``excavator play`` that started it stops, by any signal, even SIGKILL, the pipe
closes and the server goes with it.

Run by ``excavator.viewer.serve`` as ``python -m excavator.viewer.server``; it prints
``zmq_url=...`` and ``web_url=...`` on stdout, as meshcat's does.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from typing import Any

__all__ = ["LOOPBACK", "main"]

LOOPBACK = "127.0.0.1"


def _exit_when_parent_goes() -> None:
    while os.read(sys.stdin.fileno(), 4096):  # empty at end of file: the parent has gone
        pass
    os._exit(0)


def main() -> None:
    """Serve on loopback until standard input closes."""
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LoopbackBridge(ZMQWebSocketBridge):
        def make_app(self) -> Any:
            app = super().make_app()
            listen = app.listen
            app.listen = lambda port, **kw: listen(port, address=LOOPBACK, **kw)
            return app

    threading.Thread(target=_exit_when_parent_goes, daemon=True).start()
    bridge = LoopbackBridge(host=LOOPBACK)
    print(f"zmq_url={bridge.zmq_url}\nweb_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C reaches the whole process group
        bridge.run()


if __name__ == "__main__":
    main()
