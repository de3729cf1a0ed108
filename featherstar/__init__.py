"""FeatherStar: locomotion and dispersal of the feather star *Promachocrinus kerguelensis*.

The package follows the data flow of the thesis model (Owsianowski, ch. 4-5):

``seawater`` -> ``morphology`` -> ``kinematics`` -> ``hydrodynamics`` -> ``performance``
-> ``dynamics`` -> ``energetics``, orchestrated by the chain ``locomotion`` (above the steps,
below ``report`` and ``cli``); ``environment`` and ``dispersal`` for the
Southern Ocean part. ``../shared/SPEC.md`` settles the thesis's ambiguities; every
switch it names is a keyword argument here.
"""

__version__ = "0.1.0"
