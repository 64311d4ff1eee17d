"""An external controller over a socket (``wbc-mujoco run SCENARIO --controller tcp://HOST:PORT``):
the protocol (``protocol.py``, described in ``docs/controller_protocol.md``) and the testbed's
side of it (``server.py``). Clients: ``examples/wbc_socket_client.py`` (Python) and
``examples/wbc_socket_client.c`` (C)."""

__all__: list[str] = []
