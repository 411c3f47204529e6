"""afms: models of acoustically actuated artificial flagellated micro-swimmers.

Importing the package is cheap and has no side effects; the solvers, pandas and matplotlib are
imported by the functions that need them.
"""

__version__ = "0.1.0"

#: Version of the models' numerics; changes whenever a result for the same case would change.
#: It is part of every run folder's key.
MODEL_VERSION = "1"
