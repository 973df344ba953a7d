"""One way for the fmpy tests to instantiate an FMU with a logger that records what
the FMU reports."""

import ctypes

from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy


def logging_slave(unzipped, model, name, logging_on=False, formats=True):
    """An instantiated FMU2Slave of the model description `model` extracted in
    `unzipped`, and its log: a list of (status, category, message), appended by the
    FMU's logger callback. `formats`: fmpy's native logger proxy formats the message
    (vsnprintf; the FMU escapes `%` as `%%`); when false the Python logger gets the
    format as the FMU passed it (ctypes cannot read C varargs: what an importer that
    ignores them shows)."""
    log = []

    def logger(env, instance, status, category, message):
        log.append((status, category.decode(), message.decode()))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: None)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
    if formats:
        addLoggerProxy(ctypes.byref(callbacks))
    slave = FMU2Slave(guid=model.guid, unzipDirectory=unzipped, modelIdentifier=model.coSimulation.modelIdentifier,
                      instanceName=name)
    slave.instantiate(callbacks=callbacks, loggingOn=logging_on)
    # the callbacks must outlive every call into the FMU
    slave._keep = (callbacks, logger)
    return slave, log
