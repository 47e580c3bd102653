"""One process-wide FMI 2 callback struct whose logger fans out to sinks.

fmpy formats the FMU's variadic "%s" log arguments in a native proxy, and that
proxy keeps a single global pointer to the Python logger: the struct that
registered last receives every message of every instance, and once that
struct is garbage-collected the next log call crashes the process (this is
what `fmpy.simulate_fmu(logger=...)` leaves behind). So this project
registers exactly one struct, kept alive here, and dispatches from it.
"""

from ctypes import byref

from fmpy.fmi2 import (
    calloc,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    free,
)
from fmpy.logging import addLoggerProxy

#: Every message logged in this process: (instance name, status, category, text).
MESSAGES = []
_SINKS = []


def _dispatch(_env, instance_name, status, category, message):
    entry = (
        instance_name.decode("utf-8", "replace"),
        status,
        category.decode("utf-8", "replace"),
        message.decode("utf-8", "replace"),
    )
    MESSAGES.append(entry)
    for sink in list(_SINKS):
        sink(entry)


_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_dispatch)
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(_CALLBACKS))


def callbacks():
    """The struct to pass to FMU2Slave.instantiate(callbacks=...)."""
    return _CALLBACKS


def add_sink(sink):
    """Calls sink((instance, status, category, text)) for each new message."""
    _SINKS.append(sink)


def remove_sink(sink):
    if sink in _SINKS:
        _SINKS.remove(sink)


def messages_of(instance_name):
    """Texts one instance has logged so far."""
    return [m[3] for m in MESSAGES if m[0] == instance_name]
