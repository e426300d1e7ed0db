"""rotordyn: nonlinear dynamics of a rigid rotor on two axially preloaded angular-contact ball
bearings, excited by disk unbalance (spin Omega) and support vibration (frequency omega).

Example::

    import rotordyn
    system = rotordyn.System(overrides={"preload.force_n": 200})
    sweep = system.sweep(omega_bars=[0.4, 0.8], direction="up")
    sweep["p2p_yB"]            # a NumPy array, in units of z0
    sweep["meta"]["steady"]    # the summary of sweep.json

``System(config=None, overrides=None)`` loads and validates a configuration (a TOML file laid
over the embedded default, the seed paper's case, then ``overrides`` with the semantics of
``rotordyn --set``). Its methods return what the command-line tool writes: ``check()`` and
``modes()`` the objects of ``check/modes --format json``; ``sweep()``, ``frc()``,
``orbit()`` and ``poincare()`` a ``Result``: a dict of NumPy arrays keyed by the CSV column names (so
``pandas.DataFrame(result)`` is the CSV) with the JSON summary as ``result.meta``, also
``result["meta"]``; ``resonances()`` the object of ``resonances --format json``.

Errors: ``ConfigError`` (a ``ValueError``) names the configuration key or keyword argument;
``RotordynError`` (a ``RuntimeError``) is any other failure. The GIL is released while a
computation runs, so other Python threads go on; Ctrl-C stops a long call after the point it
is computing and raises ``KeyboardInterrupt``.
"""

from ._result import Result
from ._rotordyn import ConfigError, RotordynError, System, __version__

__all__ = ["System", "Result", "ConfigError", "RotordynError", "__version__"]
