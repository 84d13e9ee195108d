"""DIRECT PyBullet clients, reused: closing a world empties its client (`resetSimulation`) and
keeps it for the next world of this process instead of disconnecting.

A connect costs ~18 ms and a disconnect ~4 ms, a reset ~0.4 ms: a campaign's worker opens one world
per point. `resetSimulation` removes every body and constraint but keeps some engine parameters
(the fixed time step and the sub-step count, measured), so a reused client gets every parameter a
fresh one reports (`getPhysicsEngineParameters` right after its connect) back before it is handed
out: a world on a reused client steps exactly as on a new one
(tests/robots/physics/test_pybullet_clients.py).
"""

from __future__ import annotations

import threading

from robots.physics.pybullet.quiet import pb

_MAX_IDLE = 4  # a process rarely holds more worlds at once
_idle: list[int] = []
_lock = threading.Lock()
_fresh: dict[str, float] = {}  # a new client's engine parameters, read once per process
#: the parameters of `getPhysicsEngineParameters` that `setPhysicsEngineParameter` takes back
#: (gravity is reset by resetSimulation and set by every engine)
_SETTABLE = ("fixedTimeStep", "numSubSteps", "numSolverIterations", "numNonContactInnerIterations")


def take() -> int:
    """A connected client with an empty world and a new client's parameters."""
    with _lock:
        while _idle:
            client = _idle.pop()
            if pb.isConnected(client):
                return client
    client = pb.connect(pb.DIRECT)
    with _lock:
        if not _fresh:
            _fresh.update(pb.getPhysicsEngineParameters(physicsClientId=client))
    return client


def give_back(client: int) -> None:
    """Empty `client`'s world, restore a new client's parameters and keep it (or disconnect it
    when enough are kept)."""
    if not pb.isConnected(client):
        return
    with _lock:
        keep = len(_idle) < _MAX_IDLE and bool(_fresh)
    if not keep:
        pb.disconnect(client)
        return
    pb.resetSimulation(physicsClientId=client)
    pb.setPhysicsEngineParameter(
        **{k: _fresh[k] for k in _SETTABLE if k in _fresh}, physicsClientId=client
    )
    pb.setRealTimeSimulation(int(_fresh.get("useRealTimeSimulation", 0)), physicsClientId=client)
    with _lock:
        _idle.append(client)
