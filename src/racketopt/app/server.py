"""Start the explorer: a Bokeh server on this machine, one page per browser tab.

Bokeh is the framework because the explorer is a single page of widgets and plots whose
data change together: its server keeps one Python session per tab, and each change sends
only the changed columns of the plots' data sources to the browser. It needs nothing
beyond Bokeh itself (the ``app`` extra), and binds to 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import webbrowser

from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler
from bokeh.server.connection import ServerConnection
from bokeh.server.server import Server

from . import open_session
from .frame_page import FramePage
from .page import ExplorerPage
from ..errors import BadInput, ParameterError

#: The page of each model kind's session.
PAGES = {"lumped": ExplorerPage, "frame": FramePage}


def send_updates_whole() -> bool:
    """Make the Bokeh server send all changes of one callback as one message (PATCH-DOC).

    Bokeh's server writes every changed property as a message of its own; the browser applies
    each in a task of its own and paints between them, so one slider move (the plot data, the
    numbers, the typed entry, the sweet-spot line) cost two paints and the layouts forced in
    between. The protocol carries a list of changes per message: here the changes a callback
    makes are queued per connection and the first of its pending writes (which the server
    awaits in order after the callback) sends them all, in their order; the others find the
    queue empty. Returns False (and changes nothing) if this Bokeh's connection object lacks
    what it needs (written against Bokeh 3.9).
    """
    if getattr(ServerConnection, "_racketopt_whole", False):
        return True
    one_by_one = getattr(ServerConnection, "send_patch_document", None)
    if not callable(one_by_one):
        return False

    def send_patch_document(self, event):
        queue = self.__dict__.setdefault("_racketopt_queue", [])
        queue.append(event)

        async def flush():
            if not queue:
                return
            events = list(queue)
            queue.clear()
            if hasattr(self, "_socket"):
                await self._socket.send_message(self.protocol.create("PATCH-DOC", events))
            else:  # another Bokeh: its own way, one message per change
                for e in events:
                    await one_by_one(self, e)

        return flush()

    ServerConnection.send_patch_document = send_patch_document
    ServerConnection._racketopt_whole = True
    return True


def make_application(config_path: str | None) -> Application:
    """The Bokeh application: every new browser tab gets its own session of the config."""
    try:  # validate once, before the server starts: a design beyond the exact solution's budget too
        # (on a frame config this also builds the frame and its runners once for every tab)
        open_session(config_path)
    except ParameterError as exc:  # the explorer has no CVODES to fall back on
        why = str(exc).removeprefix("simulation.integrator: exact: ")
        why = why.replace(", or use simulation.integrator: cvodes", "")
        raise BadInput(f"{config_path or 'the paper racket'}: the explorer (always the exact solution) cannot show "
                       f"this design: {why}") from None

    def make_document(doc):
        doc.title = "racketopt explorer"
        session = open_session(config_path)
        PAGES[session.kind](session, doc)

    return Application(FunctionHandler(make_document))


def serve(config_path: str | None, port: int = 5006, address: str = "127.0.0.1", open_browser: bool = True,
          ready=None) -> None:
    """Serve the explorer until interrupted.

    Parameters
    ----------
    config_path : str or None
        The config to explore (None: the paper's racket).
    port : int
        TCP port (0: any free port; the chosen one is printed).
    address : str
        Address to bind to (default this machine only).
    open_browser : bool
        Open the page in the default browser.
    ready : callable, optional
        Called with the page's URL once the server listens (for tests and benchmarks).
    """
    send_updates_whole()
    server = Server({"/": make_application(config_path)}, port=port, address=address,
                    allow_websocket_origin=[f"{address}:{port}", f"localhost:{port}"] if port else None)
    server.start()
    port = server.port
    url = f"http://{address}:{port}/"
    print(f"racketopt explorer of {config_path or 'the paper racket'} at {url} (Ctrl+C to stop)", flush=True)
    if ready is not None:
        ready(url)
    if open_browser:
        server.io_loop.add_callback(lambda: webbrowser.open(url))
    server.io_loop.start()
