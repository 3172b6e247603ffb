"""Electric actuation: a motor turning a screw on each actuator (``drive``), the power from
the motors' shafts to the battery (``power``), and the motors' heat (``thermal``). No
Pinocchio.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
