"""The explorer's server: the changes of one callback reach the browser as one message."""

from __future__ import annotations

import asyncio

import pytest

pytest.importorskip("bokeh")
from bokeh.document import Document  # noqa: E402
from bokeh.models import Div  # noqa: E402
from bokeh.protocol import Protocol  # noqa: E402
from bokeh.server.connection import ServerConnection  # noqa: E402

from racketopt.app.server import send_updates_whole  # noqa: E402


class _Socket:
    """What a connection writes to: the messages, in order."""

    def __init__(self):
        self.sent = []

    async def send_message(self, message):
        self.sent.append(message)


def _connection() -> ServerConnection:
    conn = ServerConnection.__new__(ServerConnection)  # no websocket: the writes are collected
    conn._protocol, conn._socket = Protocol(), _Socket()
    return conn


def _changes(texts) -> list:
    doc = Document()
    divs = [Div(text="old") for _ in texts]
    for div in divs:
        doc.add_root(div)
    events = []
    doc.on_change(events.append)
    for div, text in zip(divs, texts):
        div.text = text
    return events


def test_the_changes_of_one_callback_are_one_message_in_their_order():
    assert send_updates_whole() and send_updates_whole()  # installed once
    conn = _connection()
    writes = [conn.send_patch_document(e) for e in _changes(["a", "b", "c"])]  # as the session collects them

    async def after_the_callback():  # the server awaits the pending writes in order
        for write in writes:
            await write
        # a later callback's changes are a message of their own
        for write in [conn.send_patch_document(e) for e in _changes(["d"])]:
            await write

    asyncio.run(after_the_callback())
    assert [[e["new"] for e in m.content["events"]] for m in conn._socket.sent] == [["a", "b", "c"], ["d"]]
    assert all(m.msgtype == "PATCH-DOC" for m in conn._socket.sent)
