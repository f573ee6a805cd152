"""The Meshcat server a :class:`~armkit.viz.Viewer` starts: local by default, and never orphaned.

Meshcat's own server (``meshcat.servers.zmqserver``) serves its web page on every network
interface (tornado's default address), so any machine that reaches port 7000 receives the
whole scene. This one is the same server with both sockets, the web page and the ZeroMQ
commands, bound to one address (127.0.0.1 unless the caller chooses another), and a
watchdog: the parent holds this process's standard input open, and when it closes (the
parent ended, ``kill -9`` included, or :meth:`Viewer.close`), the server exits.

Run as ``python -m armkit.viz._server --host 127.0.0.1``; it prints ``zmq_url=...`` and
``web_url=...`` lines, as Meshcat's server does.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading


def _exit_when_stdin_closes() -> None:
    """End this process when the parent's end of the standard input pipe closes."""

    def watch() -> None:
        try:
            while sys.stdin.buffer.read(4096):
                pass
        finally:
            os._exit(0)

    threading.Thread(target=watch, daemon=True, name="armkit-parent-watch").start()


def main(argv: list[str] | None = None) -> None:
    """Serve Meshcat on ``--host`` until the standard input closes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", default="127.0.0.1")
    args = parser.parse_args(argv)
    _exit_when_stdin_closes()

    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class Bridge(ZMQWebSocketBridge):
        def make_app(self):  # the web page on self.host only (tornado: every interface)
            app = super().make_app()
            listen = app.listen
            app.listen = lambda port, **kw: listen(port, address=self.host, **kw)
            return app

    bridge = Bridge(host=args.host)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
